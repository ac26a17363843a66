# Small two-species run with a conversion at iteration 2 (tests/cli/convert.sh).
nshell = 5
xk0 = 20
mcsweeps = 300
iterations = 5
random_seed = 4
binding = universal
species normal {
    count = 24
    c0 = 0.8
    w = 1
    F = 0.5
    type = 15
}
species aligned {
    count = 0
    c0 = 0.8
    w = 1
    F = 0.5
    force_model = 16
    vicsek_strength = 1
    vicsek_radius = 5
}
convert {
    from = normal
    to = aligned
    fraction = 0.5
    at_iteration = 2
}
