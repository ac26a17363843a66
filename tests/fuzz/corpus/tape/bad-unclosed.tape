species a {
 c0=1
