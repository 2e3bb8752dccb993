set M0 17000 Km -9000
show params motor
run 0.05
events 4
stats
export a.csv w1 w2 Mshaft
save s.ss
load s.ss
