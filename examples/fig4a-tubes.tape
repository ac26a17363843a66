# Fig. 4A (force-spontaneous curvature phase diagram): the tubes phase of weakly curved CMC
# with normal force; also the bottom row of Fig. 7B and SI movie S2.
# Paper parameters (Fig. 4A column of the parameter table, movie S2): kappa = 28.5, w = 2,
# rho = 20 %, C0 = 0.1, f = 0.5; normal force (force_model 0), universal binding.
#
# Run: trisurf --tape examples/fig4a-tubes.tape -d run-fig4a-tubes
# Length: 300 outer iterations of 50000 sweeps = 1.5e+07 sweeps.
# Run time: about 22 h on one core (188 sweeps/s measured at nshell 30 over the
# first 400 sweeps, RelWithDebInfo build).
# Every key is described in docs/tape.md; the species, binding and convert syntax there too.

####### Vesicle (paper: nshell = 30, N = 5*30^2+2 = 4502 vertices) #######
nshell = 30
dmax = 1.7
stepsize = 0.15

####### Membrane #######
xk0 = 28.5

####### Curved membrane proteins (CMC) #######
binding = universal
species cmc {
    fraction = 0.20           # rho = 20 % (900 at nshell 30)
    c0 = 0.1                  # weakly curved
    w = 2
    F = 0.5
    force_model = 0           # force along the outward normal
}

####### Run control (paper: mcsweeps 50,000-200,000, iterations 100-1,000) #######
mcsweeps = 50000
inititer = 0
iterations = 300
quiet = false
random_seed = 401
