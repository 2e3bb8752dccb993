# The paper reproduced with stickslip's own commands: "On the stick-slip
# phenomena in traction railway vehicles".  scripts/reproduce runs it
# in out/; by hand:   mkdir -p out && cd out && stickslip ../share/examples/paper.ss
# Every figure and table it writes lands in the current directory, and the last
# command writes report.md and report.html from all of it.

echo "== 1. Friction characteristic and tangent construction (paper eqs 1-9, Figs 2bis, 4, 5)"
characteristic to characteristic.json
plot friction to fig4_friction.png title "Friction coefficient against slip velocity (paper Fig. 4)"
plot friction to fig4_friction_rise.png range -0.005 0.06 title "The steep rise of the friction law near zero slip"
plot characteristic to fig5_characteristic.png title "Friction torque against wheel angular velocity, tangent construction (paper Figs 2bis, 5)"

echo "== 2. Steady rolling states of the paper case (M0 = 15300 Nm, Km = -10000 Nms/rad)"
show params motor
equilibria to equilibria_M0_15300.json

echo "== 3. The paper case: 10 s transient from eq 19 (Figs 6-10)"
run 10
limitcycle M0=15300 to cycle_M0_15300.json
plot time w1 w2 to fig6_wheel_speeds.png until 1 title "Angular velocities of the wheels, M<sub>0</sub> = 15300 Nm, first second (paper Fig. 6)"
plot time w1 w2 to fig6_wheel_speeds_10s.png title "Angular velocities of the wheels, M<sub>0</sub> = 15300 Nm, 10 s"
plot time Mshaft | twist to fig7_axle_twist.png until 1 title "Torsion of the wheelset axle, M<sub>0</sub> = 15300 Nm (paper Fig. 7)"
plot time wr to fig8_motor_speed.png until 1 title "Angular velocity of the motor shaft, M<sub>0</sub> = 15300 Nm (paper Fig. 8)"
plot phase w1 twist to fig9_phase_wheel.png title "Wheel 1 in the phase plane (paper Fig. 9)"
plot phase wr rtwist to fig10_phase_motor.png title "Motor shaft in the phase plane (paper Fig. 10)"
plot time w1 w2 | Mt1 Mt2 to zoom_two_cycles.png from 9.5 until 9.84 title "Two stick-slip cycles: wheel speeds and friction torques"
fatigue cycle to fatigue_M0_15300.json
export paper_M0_15300.csv t w1 w2 wr s1 s2 twist rtwist Mshaft Mcoupling Mm mode1 mode2

echo "== 4. A stronger motor: M0 = 17000 Nm (Fig. 11)"
set M0 17000
equilibria to equilibria_M0_17000.json
run 10
limitcycle M0=17000 to cycle_M0_17000.json
plot time w1 w2 to fig11_wheels_M0_17000.png until 0.5 title "Wheel motion for M<sub>0</sub> = 17000 Nm, first 0.5 s (paper Fig. 11)"
plot time w1 w2 | Mshaft to zoom_M0_17000.png from 9.9 until 10 title "M<sub>0</sub> = 17000 Nm: the axle's torsional vibration through zero slip"
export paper_M0_17000.csv t w1 w2 wr s1 s2 twist Mshaft mode1 mode2

echo "== 5. Beyond the paper: where the steady state loses stability, and what follows"
reset M0
sweep M0 14000 20000 25 transient 6 settle 3 series w1 Mshaft to sweep_M0.csv
plot sweep to fig12_bifurcation_M0.png title "Bifurcation diagram over M<sub>0</sub>: steady state and stick-slip attractor"
plot sweep to fig13_bifurcation_Mshaft.png series Mshaft title "Axle torque over M<sub>0</sub>: the fatigue load of the attractor"
# The same far beyond: where the wheels stop sticking, and the steady state is stable again.
sweep M0 14000 74000 31 transient 4 settle 2 series w1 Mshaft to sweep_M0_wide.csv
plot sweep to fig14_bifurcation_M0_wide.png title "M<sub>0</sub> up to 74000 Nm: stick-slip, then self-vibrations without stick"

echo "== 6. Where stick-slip really starts: the 40 Hz stick-slip cycle followed down in M0"
set M0 17000
limitcycle M0=17000
branch cycle M0 13000 points 80 to branch_cycles_M0.json
branch steady M0 13000 18000
plot branch to fig15_branch_cycles_M0.png title "The stick-slip cycle of M<sub>0</sub> = 17000 Nm followed down in M<sub>0</sub>: stable to 14919 Nm, below the Hopf point 15138.6 Nm"
reset M0
# The same over the motor line's slope: the Hopf point, the lowest stable
# stick-slip cycle, the fold of cycles and the hysteresis band as curves.
branch onset M0 Km -12000 -8000 3 to onset_Km.csv
plot onset to fig16_onset_Km.png
# The same as curves: the fold and Neimark-Sacker points of the stick-slip cycles continued
# in (M0, Km), the rows points of the curves (the report's onset section shows this chart).
branch onset M0 Km -12000 -8000 3 curves to onset_chart_Km.csv
plot onset to fig16b_onset_chart_Km.png

echo "== 7. Coexisting attractors: the attractor followed up and down in M0, and basins at 15200 Nm"
# Up from rolling, down from the 40 Hz cycle, each point from the previous one's attractor
# (the report's section on coexisting attractors uses this sweep).
sweep M0 14900 15650 16 follow both to follow_M0.csv
plot sweep to fig17_follow_M0.png title "The attractor followed up from rolling and down from the 40 Hz cycle: hysteresis"
# Just above the Hopf point: which start states reach the 40 Hz cycle, which the irregular attractor
# (the other coordinates from the 40 Hz cycle's section state at 15650 Nm).
set M0 15650
limitcycle M0=15650
set M0 15200
basin twist -0.003 0.006 10 w1 2.6 4.4 7 around cycle to basin_M0_15200.csv
plot basin to fig18_basin_M0_15200.png title "Basins at M<sub>0</sub> = 15200 Nm: the 40 Hz stick-slip cycle and the irregular attractor"
reset M0

echo "== 8. Beyond the paper: the adhesion controller it proposes (set control slip)"
control 15300 17000 to control_M0.json plot fig19_control.png

echo "== 9. The report"
report report
