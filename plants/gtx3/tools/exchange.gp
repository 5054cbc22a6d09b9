# Torso and sole attitude, COP and COM velocity around support exchanges, from a gtx3_trace CSV:
#   gnuplot -e "f='OUT.csv'" plants/gtx3/tools/exchange.gp      (writes exchange.png)
if (!exists("f")) f = 'trace.csv'
if (!exists("t0")) t0 = 3.0
if (!exists("t1")) t1 = 6.0
set datafile separator ','
set key autotitle columnhead
set terminal pngcairo size 1400,1000
set output 'exchange.png'
set multiplot layout 3,1
set xrange [t0:t1]
set grid
set ylabel 'rad'
plot f u 't':'torso_pitch' w l t 'torso pitch', '' u 't':'torso_roll' w l t 'torso roll', \
     '' u 't':'rfoot_pitch' w l t 'right sole pitch', '' u 't':'lfoot_pitch' w l t 'left sole pitch'
set ylabel 'm (support frame)'
plot f u 't':'zmp_x_A' w lp pt 7 ps 0.4 t 'COP x', '' u 't':'zmp_y_A' w l t 'COP y', \
     -0.075 w l dt 2 t 'heel + 5 mm', 0.055 w l dt 2 t 'toe - 5 mm'
set ylabel 'm/s'
plot f u 't':'tr_vx_A' w l t 'true COM vx', '' u 't':'ref_vx' w l t 'reference vx'
