# The legacy single-species keys cannot be combined with species sections.
nshell = 10
number_of_vertices_with_c0 = 50
c0 = 0.5
species a {
    count = 10
    c0 = 1
    w = 1
    F = 1
}
w = 2
force_model = 2
