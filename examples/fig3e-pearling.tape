# Fig. 3E (evolution at four points of the f-w plane), pearling phase; also a point of Fig. 2A.
# Fig. 3E: f = 0.4, w = 4.16, the simulation that ends in the pearling phase
# (pearled CMC clusters that coarsen).
# Paper parameters (Fig. 2 column of the parameter table): kappa = 20, C0 = 1, rho = 10 %,
# f = 0.4, w = 4.16; normal force (force_model 0), universal binding, no adhesion.
#
# Run: trisurf --tape examples/fig3e-pearling.tape -d run-fig3e-pearling
# Length: 300 outer iterations of 50000 sweeps = 1.5e+07 sweeps.
# Run time: about 17 h on one core (245 sweeps/s measured at nshell 30 over the
# first 400 sweeps, RelWithDebInfo build).
# Every key is described in docs/tape.md; the species, binding and convert syntax there too.

####### Vesicle (paper: nshell = 30, N = 5*30^2+2 = 4502 vertices) #######
nshell = 30
dmax = 1.7
stepsize = 0.15

####### Membrane #######
xk0 = 20                      # bending modulus kappa (k_BT)

####### Curved membrane proteins (CMC) #######
binding = universal           # any two CMC bind with (w_a + w_b)/2 (bond_model 0)
species cmc {
    fraction = 0.10           # rho = 10 % of the N vertices (450 at nshell 30)
    c0 = 1.0                  # spontaneous curvature C0 (1/l_min)
    w = 4.16                     # binding strength (k_BT)
    F = 0.4                     # active force f (k_BT/l_min), along the outward normal
    force_model = 0
}

####### Run control (paper: mcsweeps 50,000-200,000, iterations 100-1,000) #######
mcsweeps = 50000
inititer = 0
iterations = 300
quiet = false
random_seed = 305
