# bond_model and binding disagree; later, an unknown binding name is reported alone.
nshell = 10
bond_model = 2
binding = table
