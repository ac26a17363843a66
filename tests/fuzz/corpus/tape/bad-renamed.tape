# keys of trisurf-ng's main branch
volume_switch=2
adhesion_z=-5
