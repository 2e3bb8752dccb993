set friction regularised; set eps 1e-3
run 0.01
show series
help run
history 3
reset
