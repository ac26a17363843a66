# Written for trisurf's tests to look like the sample tape that trisurf-ng currently ships
# (sample_tapes/tape): the same keys (reference-model.md §10.2) and the values issue 22 names
# (npoly 0 with internal_poly 1 and nmono 10, spherical_harmonics_coefficients 21, pressure 10 with
# pswitch 0). It is reconstructed from the key list, not copied; comments and other values are ours.
# tests/cli/field_tapes.sh runs it unchanged (with -c overrides that only make the run short).

## mesh
nshell=17
dmax=1.7
dmin_interspecies=1.2
xk0=20.0
stepsize=0.15

## pressure: the value is there, the switch is off
pswitch=0
pressure=10.0

## volume and area
constvolswitch=0
constvolprecision=1e-14
constareaswitch=0
stretchswitch=0
xkA0=1.0

## polymers: none, but their parameters are filled in
npoly=0
nmono=10
k_spring=800
# every second polymer inside (only matters with npoly > 0)
internal_poly=1

## filaments and nucleus: none
nfil=0
nfono=3
xi=100
R_nucleus=0
R_nucleusX=0
R_nucleusY=0
R_nucleusZ=0

## cells
nxmax=60
nymax=60
nzmax=60

## run control
mcsweeps=1000
inititer=0
iterations=1000
quiet=false
# the shape spectrum, l = 0..20 of every snapshot
spherical_harmonics_coefficients=21

## parallelism (single core anyway)
multiprocessing=none
smp_cores=1
cluster_nodes=50
distributed_processes=50

## curved proteins
number_of_vertices_with_c0=100
c0=0.5
w=1.0
F=0.0
bond_model=0
curvature_model=0
xk2=0
force_model=0
vicsek_strength=0.1
vicsek_radius=4.0

## plates: off
plane_confinement_switch=0
plane_d=10
plane_F=1.0

## adhesion: off
type_of_adhesion_model=0
adhesion_switch=0
adhesion_cuttoff=1
adhesion_strength=1.0
adhesion_radius=5.0
z_adhesion=-10.0
allow_xy_plane_movement=0
force_balance_along_z_axis=0
