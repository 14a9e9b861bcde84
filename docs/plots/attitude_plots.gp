part = exists("ARGC") && ARGC > 0 ? ARG1 : ''
set terminal pngcairo size 1100,700 font 'sans,10' noenhanced
set grid
set datafile missing 'NaN'
set key top right
set output 'attitude_spin_axis.png'.part
set multiplot layout 2,1 title 'spin axis in the body frame (direction of the angular momentum), segments and events (red: event, orange dashed: nutation without an MPA change)'
unset arrow
set arrow from 0.8332979463, graph 0 to 0.8332979463, graph 1 nohead lw 2 lc rgb '#d62728' front
set arrow from 2.500007161, graph 0 to 2.500007161, graph 1 nohead lw 1.5 dt 2 lc rgb '#ff7f0e' front
set xlabel 'time since the first sample (h)'
set ylabel 'OCS tilt x (deg)'
plot 'attitude_track.dat' u 1:2 w d lc rgb '#aaaaaa' t 'samples', 'attitude_windows.dat' u 1:2 w p pt 7 ps 0.35 lc rgb '#1f77b4' t 'window mean', 'attitude_segments.dat' u 1:2 w l lw 3 lc rgb '#2ca02c' t 'segment MPA'
set ylabel 'OCS tilt y (deg)'
plot 'attitude_track.dat' u 1:3 w d lc rgb '#aaaaaa' t 'samples', 'attitude_windows.dat' u 1:3 w p pt 7 ps 0.35 lc rgb '#1f77b4' t 'window mean', 'attitude_segments.dat' u 1:3 w l lw 3 lc rgb '#2ca02c' t 'segment MPA'
unset multiplot
unset arrow
set arrow from 0.8332979463, graph 0 to 0.8332979463, graph 1 nohead lw 2 lc rgb '#d62728' front
set arrow from 2.500007161, graph 0 to 2.500007161, graph 1 nohead lw 1.5 dt 2 lc rgb '#ff7f0e' front
set output 'attitude_nutation.png'.part
set logscale y
set format y '%g'
set title 'nutation half-angle, RMS per window (fits: event at 0.8333 h: 0.887 deg, tau 900.3 s; pulse at 2.5 h: 0.368 deg, tau 899.5 s)'
set xlabel 'time since the first sample (h)'
set ylabel 'nutation half-angle (deg)'
plot 'attitude_windows.dat' u 1:($4>0?$4:1/0) w p pt 7 ps 0.45 lc rgb '#1f77b4' t 'measured (noise removed)', '' u 1:($5>$6/100?$5:1/0) w l lw 2 lc rgb '#000000' t 'fitted decay', '' u 1:6 w l dt 2 lc rgb '#777777' t 'noise floor of one window'
unset logscale y
set format y '%g'
set terminal pngcairo size 880,520 font 'sans,10' noenhanced
unset arrow
set output 'attitude_mpa.png'.part
set size ratio -1
set multiplot layout 1,2 title 'MPA estimates with 3-sigma ellipses (solid: random part; dashed: with the alignment floor); offsets from each estimate'
set xlabel 'OCS tilt x offset (arcsec)'
set ylabel 'OCS tilt y offset (arcsec)'
set title 'segment 1: tilt (-0.01948, -0.00664) deg'
plot 'attitude_mpa_1.dat' index 0 w l lw 2 lc rgb '#1f77b4' t 'random, 3 sigma', '' index 1 w l dt 2 lw 2 lc rgb '#ff7f0e' t 'with floor', '+' u (0):(0) every ::0::0 w p pt 7 ps 1 lc rgb 'black' t 'estimate'
set title 'segment 2: tilt (-0.83234, -0.91113) deg'
plot 'attitude_mpa_2.dat' index 0 w l lw 2 lc rgb '#1f77b4' t 'random, 3 sigma', '' index 1 w l dt 2 lw 2 lc rgb '#ff7f0e' t 'with floor', '+' u (0):(0) every ::0::0 w p pt 7 ps 1 lc rgb 'black' t 'estimate'
unset multiplot
set size noratio
