# Exploring one parameter: the slope Km of the motor characteristic.
# A flatter motor line (Km nearer zero) meets the friction curve at a larger
# slip; a steeper one can stabilise the drive.  For each Km: the steady
# states and their stability, a transient, and its limit cycle if there is one.
#   stickslip share/examples/explore_Km.ss       (writes explore_Km_*.png here)
set M0 15300
echo "== Km = -6000 Nms/rad"
set Km -6000
equilibria
run 5
limitcycle Km=-6000
plot time w1 w2 to explore_Km_6000.png until 1
echo "== Km = -10000 Nms/rad (the paper's)"
set Km -10000
equilibria
run 5
limitcycle Km=-10000
echo "== Km = -20000 Nms/rad: a steep motor line"
set Km -20000
equilibria
run 5
plot time w1 w2 to explore_Km_20000.png until 1
echo "== where does the steady state lose stability, with M0 held at 15300 Nm?"
sweep Km -30000 -5000 11
