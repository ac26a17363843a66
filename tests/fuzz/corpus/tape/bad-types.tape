# booleans are true/false, yes/no, on/off; floats must be finite numbers
quiet=0
xk0 = nan
dmax = inf
c0 = 0.5x
random_seed = -1
pswitch = 2
force_model = 5
vicsek_radius = -1
nxmax = 3000000000
