# Species names: a duplicate, the reserved name of species 0, a name that is not an identifier,
# and a section without a name.
nshell = 10
species convex {
    count = 10
    c0 = 1
    w = 1
    F = 1
}
species convex {
    count = 20
    c0 = 1
    w = 1
    F = 1
}
species membrane {
    count = 5
    c0 = 0
    w = 0
    F = 0
}
species "two words" {
    count = 5
    c0 = 0
    w = 0
    F = 0
}
species {
    count = 5
}
