# the default number_of_vertices_with_c0 (50) exceeds N = 22: the error cites nshell
nshell=2
