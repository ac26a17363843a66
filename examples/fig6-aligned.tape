# Figs. 6 and 7 (force alignment): finger-like tubular protrusions of highly curved CMC whose
# forces are aligned Vicsek-like over their connected cluster (paper Eq. 6); the top row of
# Fig. 7B and SI movie S1; a point of the s-r diagram of Fig. 6A.
# Paper parameters (Fig. 6/7 columns of the parameter table, movie S1): kappa = 28.5, w = 2,
# rho = 20 %, C0 = 0.4, f = 0.2, s = 0.5, r = 30 (hops); Vicsek alignment (force_model 16),
# universal binding. Fig. 7A uses s = 0.75, r = 15 instead.
#
# Run: trisurf --tape examples/fig6-aligned.tape -d run-fig6-aligned
# Length: 300 outer iterations of 50000 sweeps = 1.5e+07 sweeps.
# Run time: about 16 h on one core (264 sweeps/s measured at nshell 30 over the
# first 400 sweeps, RelWithDebInfo build); the aligned forces' cluster searches grow with the
# clusters, so expect up to about twice that.
# Every key is described in docs/tape.md; the species, binding and convert syntax there too.

####### Vesicle (paper: nshell = 30, N = 5*30^2+2 = 4502 vertices) #######
nshell = 30
dmax = 1.7
stepsize = 0.15

####### Membrane #######
xk0 = 28.5

####### Curved membrane proteins (CMC) #######
binding = universal
species aligned {
    fraction = 0.20           # rho = 20 % (900 at nshell 30)
    c0 = 0.4
    w = 2
    F = 0.2
    force_model = 16          # Vicsek: direction = n_i + s * sum of the normals of the connected
    vicsek_strength = 0.5     #   CMC within r hops, normalised
    vicsek_radius = 30
}

####### Run control (paper: mcsweeps 50,000-200,000, iterations 100-1,000) #######
mcsweeps = 50000
inititer = 0
iterations = 300
quiet = false
random_seed = 601
