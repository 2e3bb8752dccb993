# The limiting case: the motor line RM of the tangent construction (paper
# eqs 4-9) is the steepest that meets the friction curve only once.  Set M0
# and Km from it (exact construction, then the paper's rounding) and see what
# the drive does there.
#   stickslip share/examples/limiting.ss
characteristic setmotor
show M0 Km
equilibria
run 5
plot time w1 w2 to limiting_exact.png
echo "== the same with the paper's rounded construction (M0 = 15275, Km = -9931)"
characteristic paper setmotor
equilibria
run 5
limitcycle limiting-paper
plot time w1 w2 to limiting_paper.png
