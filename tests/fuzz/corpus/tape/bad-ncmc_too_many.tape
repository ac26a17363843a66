# N = 5*2^2+2 = 22 vertices, 23 CMC requested
nshell=2
number_of_vertices_with_c0=23
