set terminal pngcairo size 1000,800
set output 'cleat.png'
set datafile separator ','
set multiplot layout 2,1 title 'cleat 0.004 x 0.2 m at 10 m/s: nonlinear vs linear'
set grid
set xrange [0.035:0.115]
set ylabel 'Fx [N]'
plot 'cleat.csv' every ::1 using 1:3 with lines lw 2 title 'nonlinear', '' every ::1 using 1:5 with lines title 'linear, raw road', '' every ::1 using 1:7 with lines lw 2 title 'linear, golden-tyre envelope', '' every ::1 using 1:9 with lines dt 2 title 'linear, geometric closing', '' every ::1 using 1:11 with lines dt 3 lw 2 lc rgb 'black' title 'nonlinear, on the envelope'
set ylabel 'Fz [N]'
set xlabel 't [s]'
plot 'cleat.csv' every ::1 using 1:4 with lines lw 2 title 'nonlinear', '' every ::1 using 1:6 with lines title 'linear, raw road', '' every ::1 using 1:8 with lines lw 2 title 'linear, golden-tyre envelope', '' every ::1 using 1:10 with lines dt 2 title 'linear, geometric closing', '' every ::1 using 1:12 with lines dt 3 lw 2 lc rgb 'black' title 'nonlinear, on the envelope'
unset multiplot
