# midair_restitution_peak's e-grid probes (cases/midair_restitution_peak/e_grid_probes.sh): the flux
# against the mid-air restitution e at theta = 0.44, relative to the same setting's flux with mid-air
# collisions off, one line per setting (contact time tau_c, bed-height rule), with the thesis' peak
# (fig. 7.8: a maximum at e = 0.7-0.75, about twice the off flux) marked.
# Usage: gnuplot -e "table='cases/midair_restitution_peak/results/e_grid_probes/flux_vs_e.tsv'; output='x.png'" plots/midair_e_grid_probes.gp
if (!exists("table")) table = 'cases/midair_restitution_peak/results/e_grid_probes/flux_vs_e.tsv'
if (!exists("output")) output = 'flux_ratio_vs_e.png'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced
settings = system("awk -F'\t' '!/^#/ && $1 != \"setting\" && $4 == 0.44 {print $1}' ".table." | uniq | tr '\n' ' '")
set terminal pngcairo size 800,560
set termoption noenhanced
set output output
set title "flux against the mid-air restitution e at theta = 0.44, over the flux with mid-air collisions off\n(thesis fig. 7.8: a maximum at e = 0.7-0.75 (shaded), about twice off (+))"
set xlabel "mid-air restitution e"; set ylabel "q~(e) / q~(off)"; set key top left
set xrange [0.45:1.05]; set yrange [0:*]
set object 1 rect from 0.7, graph 0 to 0.75, graph 1 fc rgb "#ffe0b0" fs solid 0.5 behind
set arrow 1 from 0.45, 1 to 1.05, 1 nohead dt 2 lc rgb "gray"
# the error of the ratio from q's own error alone (the off flux's error is a few per cent of it)
plot for [i=1:words(settings)] table using (strcol(1) eq word(settings, i) && $4 == 0.44 && $5 >= 0 ? $5 : NaN):8:($8 * $7 / $6) \
       with yerrorlines lc i pt 7 title word(settings, i), \
     '+' using (0.725):(2.0) every ::0::0 with points pt 1 ps 3 lw 2 lc rgb "black" title "thesis, fig. 7.8"
