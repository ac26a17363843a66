# Two CMC species (tests/unit/test_tape.c): convex active CMC with proportional inhibition and
# passive concave inhibitors, a binding table and one conversion.
nshell = 4                 # N = 82
xk0 = 28.5
xk2 = -0.5
force_model = 0            # the default of species that do not set one
vicsek_strength = 0.25
vicsek_radius = 6
adhesion_strength = 0.75
iterations = 20
binding = table
# a list may span lines and end with a comma; comments cannot be inside it
binding_table = {"convex:concave=0.5",
                 "convex:convex=1.5", "concave : membrane = 0.25",}

species convex {
    fraction = 0.25        # 20.5 -> 21 vertices
    c0 = 0.8
    w = 2
    F = 0.5
    force_model = 2        # proportional inhibition
}

species concave
{
    count = 10
    c0 = -0.5
    w = 2.5
    F = 0
    xk0 = 30
    inhibitor = yes
    type = 45              # not active
    adhesion_strength = 0
}

convert {
    from = "convex"
    to = 'concave'
    fraction = 0.5
    at_iteration = 3
}
