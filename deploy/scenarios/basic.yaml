# The basic algorithm: react to every lost connection (thesis ch. 4.2).
algorithm: basic
robots: 10
