# Exact stick/slip against the regularised law tanh(s/eps) tau(|s|): the same
# drive and start, the limit cycle of each, and how the regularised cycle
# approaches the exact one as eps shrinks (and how much longer it takes).
#   stickslip share/examples/exact_vs_regularised.ss
echo "== exact stick/slip (stuck mode, events)"
run 10
limitcycle exact
plot time w1 w2 to exact_cycle.png from 9.5 until 9.84
echo "== regularised, eps = 1e-3 m/s"
set friction regularised eps 1e-3
run 10
limitcycle eps=1e-3
echo "== regularised, eps = 1e-5 m/s"
set eps 1e-5
run 10
limitcycle eps=1e-5
plot time w1 w2 to regularised_cycle.png from 9.5 until 9.84
stats
