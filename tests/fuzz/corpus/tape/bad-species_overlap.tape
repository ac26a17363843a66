# N = 5*4^2+2 = 82 vertices: 50 + round(0.5*82) = 91 vertices overlap.
nshell = 4
species a {
    count = 50
    c0 = 1
    w = 1
    F = 1
}
species b {
    fraction = 0.5
    c0 = -1
    w = 1
    F = 0
}
