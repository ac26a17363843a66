# Fig. 4C(i) (mixtures of active convex and passive concave CMC): no inhibition
# (force_model 0): the convex CMC push along the normal whatever their neighbours.
# Paper parameters (Fig. 4C column of the parameter table): kappa = 28.5, w = 2, active convex
# CMC C0 = 0.8, f = 0.5, rho = 10 %; passive concave CMC rho = 10 % with C0- in [-0.75, 0]
# (Fig. 4C's x-axis). This tape takes C0- = -0.6, the case of the internal sacks of Fig. 5; change
# the concave c0 for the other columns. Universal binding: both kinds bind each other equally.
#
# Run: trisurf --tape examples/fig4c-mixture-none.tape -d run-fig4c-mixture-none
# Length: 300 outer iterations of 50000 sweeps = 1.5e+07 sweeps.
# Run time: about 15 h on one core (279 sweeps/s measured at nshell 30 over the
# first 400 sweeps, RelWithDebInfo build).
# Every key is described in docs/tape.md; the species, binding and convert syntax there too.

####### Vesicle (paper: nshell = 30, N = 5*30^2+2 = 4502 vertices) #######
nshell = 30
dmax = 1.7
stepsize = 0.15

####### Membrane #######
xk0 = 28.5

####### Curved membrane proteins (CMC): two species #######
binding = universal           # convex and concave CMC bind each other (paper: "bind equally")
species convex {
    fraction = 0.10           # rho = 10 % (450 at nshell 30)
    c0 = 0.8
    w = 2
    F = 0.5
    force_model = 0           # no inhibition (force_model 0)
}
species concave {
    fraction = 0.10           # rho = 10 %
    c0 = -0.6                 # C0- (Fig. 4C: -0.75 ... 0)
    w = 2
    F = 0                     # passive
    inhibitor = auto          # inhibits its neighbours' force in models 2 and 3 (c0 < 0)
}

####### Run control (paper: mcsweeps 50,000-200,000, iterations 100-1,000) #######
mcsweeps = 50000
inititer = 0
iterations = 300
quiet = false
random_seed = 501
