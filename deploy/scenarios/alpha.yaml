# The alpha-algorithm (thesis fig. 4.3): BACK when the degree falls below alpha.
algorithm: alpha
alpha: 6
robots: 20
