set terminal pngcairo size 1000,420 font 'Sans,10'
set datafile commentschars '#'
set grid
set key off
set output 'docs/plots/fig3_boom_mass_cm.png'
set multiplot layout 1,2 title 'Figure 3: kept boom mass and boom CM vs break location (MMS SDP boom)'
set xlabel 'break location X from attachment (m)'
set ylabel 'boom mass (kg)'
plot 'docs/plots/fig3.csv' using 1:2 with lines lw 2
set ylabel 'boom CM from attachment (m)'
plot 'docs/plots/fig3.csv' using 1:3 with lines lw 2
unset multiplot
set output 'docs/plots/fig7_mpa_change.png'
set multiplot layout 1,2 title 'Figure 7: net MPA change and its slope vs break location (boom 1, fill 0.3)'
set ylabel 'MPA change {/Symbol F} (deg)'
plot 'docs/plots/fig7.csv' using 1:2 with lines lw 2
set ylabel 'd{/Symbol F}/dX (deg/m)'
set yrange [-0.06:0]
plot 'docs/plots/fig7.csv' using 1:3 with lines lw 2
unset multiplot
unset yrange
set terminal pngcairo size 700,420 font 'Sans,10'
set output 'docs/plots/fig7_dx_3sigma.png'
set logscale y
set title 'Eq. 35 break-location 3-sigma (MPA 3-sigma 0.003 deg)'
set ylabel '3-sigma {/Symbol D}X (m)'
plot 'docs/plots/fig7.csv' using 1:4 with lines lw 2
