set terminal pngcairo size 1400,460 font 'Sans,10'
set datafile commentschars '#'
set grid
set output 'docs/plots/locate_likelihood.png'
set multiplot layout 1,3 title 'Likelihood of the break location, boom 1 severed (truth: full model, one noise draw; fuel sigma 0.01; solid: severed, dashed: undeployed hypothesis)'
set ylabel '{/Symbol D}(-2 ln L)'
set yrange [0:40]
set key top right
f = 'docs/plots/locate_likelihood.csv'
set title 'main wire'
set xlabel 'break location X (m)'
plot for [i=0:2] f index i using 1:2 with lines lw 2 lc i+1 title sprintf('X_{true} = %s m', word('2 20 45', i+1)), for [i=0:2] f index i using 1:3 with lines dt 2 lw 1 lc i+1 notitle, 9 with lines lc rgb 'black' dt 3 title '3-sigma level'
set title 'preamplifier'
set xrange [56.95:57.12]
set xlabel 'X (m)'
plot f index 3 using 1:2 with lines lw 2 lc 4 title 'X_{true} = 57.03 m', f index 3 using 1:3 with lines dt 2 lw 1 lc 4 notitle, 9 with lines lc rgb 'black' dt 3 notitle
set title 'thin wire and sphere'
set xrange [57.0:58.92]
plot for [i=4:5] f index i using 1:2 with lines lw 2 lc i+1 title sprintf('X_{true} = %s m', word('58.0 58.86', i-3)), for [i=4:5] f index i using 1:3 with lines dt 2 lw 1 lc i+1 notitle, 9 with lines lc rgb 'black' dt 3 notitle
unset multiplot
unset xrange
unset yrange
unset title
set terminal pngcairo size 860,500 font 'Sans,10'
set output 'docs/plots/locate_width.png'
set logscale y
set xlabel 'break location X (m)'
set ylabel '3-sigma interval full width (m)'
set title 'Break-location interval vs the Cramer-Rao bound (boom 1 severed, fill 0.3)'
set key top right
$paper << EOD
1 6
29.45 0.5
56 0.25
EOD
plot 'docs/plots/locate_width.csv' using 1:2 with lines lw 2 title 'likelihood set (noise-free shift)', '' using 1:3 with lines dt 2 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel {/Symbol s} 0.01', '' using 1:4 with lines dt 3 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel known', $paper using 1:2 with points pt 7 ps 1.5 title 'paper, Eq. 35 (6 m / 50 cm / 20-30 cm)', 'docs/plots/locate_width_mc.csv' using 1:2 with points pt 5 ps 1.2 title 'validate-locate median width, all booms and modes (8 m bins)', '' using 1:3 with points pt 4 ps 1.8 title 'validate-locate median Cramer-Rao 3{/Symbol s} with fuel, same trials'
unset logscale y
set terminal pngcairo size 1100,400 font 'Sans,10'
set output 'docs/plots/locate_mode.png'
set multiplot layout 1,2 title 'Can the mode be told? P(true mode | boom 1) for a noise-free shift (0.5: the modes predict the same shift)'
set yrange [0:1.05]
set ylabel 'P(true mode | boom)'
set key bottom right
set title 'main wire'
set xrange [0:57]
set xlabel 'break location X (m)'
plot 'docs/plots/locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 using 1:2 with lines lw 2 title 'undeployed'
set title 'preamplifier, thin wire, sphere'
set xrange [56.9:58.92]
plot 'docs/plots/locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 using 1:2 with lines lw 2 title 'undeployed'
unset multiplot
unset xrange
unset yrange
unset title
set terminal pngcairo size 1100,460 font 'Sans,10'
set output 'docs/plots/locate_pairs.png'
set multiplot layout 1,2 title 'Two booms at once: X_1 = 30 m, X_2 = 40 m'
set title 'opposite booms 1+2, one observation: {/Symbol D}(-2 ln L)'
set xlabel 'X_1 (m)'
set key bottom right box opaque
set ylabel 'X_2 (m)'
set xrange [0:59]
set yrange [0:59]
set cbrange [0:40]
set size ratio -1
set palette defined (0 '#08306b', 11.83 '#6baed6', 11.84 '#f7fbff', 40 '#ffffff')
plot 'docs/plots/locate_pairs_map.csv' using 1:2:3 with image notitle, 'docs/plots/locate_pairs.csv' index 0 using 1:2 with points pt 7 ps 0.5 lc rgb 'orange' title 'consistent curve (samples)', '' index 1 using 1:2 with points pt 3 ps 2 lc rgb 'red' title 'truth'
set title 'resolved: 3-sigma regions (2 dof, Fisher)'
set xrange [26:34]
set yrange [36:44]
plot 'docs/plots/locate_pairs.csv' index 2 using 1:2 with lines lw 2 title 'booms 1+2, sequence of two', '' index 3 using 1:2 with lines lw 2 title 'booms 1+3 (90 deg apart), one observation', '' index 1 using 1:2 with points pt 3 ps 2 lc rgb 'red' title 'truth'
unset multiplot
