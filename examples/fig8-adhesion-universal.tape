# Fig. 8A (top, universal binding) and SI movie S3: a vesicle adhered to a flat
# substrate with normal-force and aligned-force CMC; the two kinds bind each other.
# Paper parameters (Fig. 8 column of the parameter table, movies S3/S4): kappa = 28.5, w = 2,
# C0 = 0.8, f = 0.5, w_ad = 0.25, rho_normal = rho_aligned = 10 %, aligned force s = 1, r = 15.
# Protocol of the paper: the vesicle first spreads on the substrate with normal-force CMC only
# (here 20 %); then "we convert randomly half of the CMC to aligned-force behaviour". The paper
# does not give the length of the spreading phase: this tape converts at the start of outer
# iteration 50 (the convert section below). Adhesion as in the reference's flat substrate: step
# potential of range 1 l_min, hard floor at z_adhesion, just below the bottom apex of the initial
# bipyramid at -nshell*z0 = -30*0.6308773 = -18.9263.
# Universal binding (bond_model 0): any two CMC bind with (w_a + w_b)/2.
#
# Run: trisurf --tape examples/fig8-adhesion-universal.tape -d run-fig8-adhesion-universal
# Length: 350 outer iterations of 50000 sweeps = 1.75e+07 sweeps.
# Run time: about 21 h on one core (227 sweeps/s measured at nshell 30 over the
# first 400 sweeps, RelWithDebInfo build); the aligned forces' cluster searches grow with the
# clusters, so expect up to about twice that.
# Every key is described in docs/tape.md; the species, binding and convert syntax there too.

####### Vesicle (paper: nshell = 30, N = 5*30^2+2 = 4502 vertices) #######
nshell = 30
dmax = 1.7
stepsize = 0.15

####### Membrane #######
xk0 = 28.5

####### Flat adhesive substrate #######
type_of_adhesion_model = 1    # flat substrate, step potential
adhesion_switch = 1           # hard floor at z_adhesion; z is not recentred
adhesion_cuttoff = 1          # range of the potential (l_min)
adhesion_strength = 0.25      # w_ad, given to every vertex
z_adhesion = -18.93           # just below -nshell*z0 = -18.9263 (at nshell 30)
allow_xy_plane_movement = 0
force_balance_along_z_axis = 0

####### Curved membrane proteins (CMC): two species #######
binding = universal           # normal and aligned CMC bind each other (bond_model 0)
species normal {
    fraction = 0.20           # all CMC start normal (900 at nshell 30); half are converted below
    c0 = 0.8
    w = 2
    F = 0.5
    force_model = 0           # force along the outward normal
    type = 15                 # bonding|active|adhesive|anisotropic, no Vicsek bit: as in the
}                            #   paper's runs, normal CMC do not relay the alignment
species aligned {
    count = 0                 # created by the conversion
    c0 = 0.8
    w = 2
    F = 0.5
    force_model = 16          # Vicsek alignment over the connected aligned CMC
    vicsek_strength = 1
    vicsek_radius = 15
}

####### Fig. 8 protocol: half of the normal CMC become aligned, at random #######
convert {
    from = normal
    to = aligned
    fraction = 0.5
    at_iteration = 50         # the start of outer iteration 50, before its sweeps
}

####### Run control (paper: mcsweeps 50,000-200,000, iterations 100-1,000) #######
mcsweeps = 50000
inititer = 0
iterations = 350
quiet = false
random_seed = 801
