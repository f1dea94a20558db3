set terminal pngcairo size 1000,800
set output 'bode.png'
set datafile separator ','
set multiplot layout 2,1
set logscale y
set ylabel '|G|'
set grid
plot 'tf.csv' every ::1 using 1:2 with lines title 'Fx/ground_z', 'tf.csv' every ::1 using 1:4 with lines title 'Fz/ground_z', 'tf.csv' every ::1 using 1:6 with lines title 'Fx/patch_10_2', 'tf.csv' every ::1 using 1:8 with lines title 'Fz/patch_10_2'
unset logscale y
set ylabel 'phase [deg]'
set xlabel 'f [Hz]'
plot 'tf.csv' every ::1 using 1:3 with lines notitle, 'tf.csv' every ::1 using 1:5 with lines notitle, 'tf.csv' every ::1 using 1:7 with lines notitle, 'tf.csv' every ::1 using 1:9 with lines notitle
unset multiplot
