# Values in species sections follow the rules of the global keys; c0, w and F are required.
nshell = 10
species a {
    count = 10
    c0 = nan
    w = 1
    F = 1
    xk0 = -1
    force_model = 5
    vicsek_radius = -2
    type = 300
    inhibitor = maybe
    count = 3;
}
species b {
    count = 10
}
