# Figures of intermittent_bursts (thesis figs. 6.1-6.6).
# Usage: gnuplot -e "dir='build/cases/intermittent_bursts/ci'" plots/intermittent_bursts.gp
if (!exists("dir")) dir = 'build/cases/intermittent_bursts/ci'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced

# the runs of the series figure (bursts.tsv: label, u*, ratio, <eps>, e, q, active fraction,
# regime, ...): those at the settings of figs. 6.1-6.3 and 6.5 (<eps> = 0.03 and 0.05, e = 0.65,
# the first seed), or every run with a tracer when the plan has none there (a custom one); every
# run's series is in series/<label>.tsv
labels = system("awk -F'\t' '!/^#/ && ($4 == 0.03 || $4 == 0.05) && $5 == 0.65 && $1 ~ /_seed1$/ {print $1}' ".dir."/bursts.tsv | tr '\n' ' '")
if (words(labels) == 0) labels = system("awk -F'\t' '!/^#/ && $4 > 0 {print $1}' ".dir."/bursts.tsv | tr '\n' ' '")
n = words(labels)
level = system("awk '/^# a burst/ {for (i = 1; i <= NF; ++i) if ($i == \"(q\") {print $(i + 2); exit}}' ".dir."/bursts.tsv")
about(l) = system("awk -F'\t' '$1 == \"".l."\" {printf \"u* = %.3f m/s (u*/u*_t = %.2f), <eps> = %g, e = %g: %s, %.0f%% of the time\", $2, $3, $4, $5, $8, 100*$7}' ".dir."/bursts.tsv")
grids = system("awk -F'\t' '!/^#/ && NF > 1 {print $1}' ".dir."/regime_map.tsv | uniq | tr '\n' ' '")

# the runs the preset filmed with its laser sheet (instrument_vs_detector.tsv, laser_sheet/<label>.tsv)
filmed = system("test -f ".dir."/instrument_vs_detector.tsv && awk -F'\t' '!/^#/ && $2 == \"detector\" {print $1}' ".dir."/instrument_vs_detector.tsv | tr '\n' ' '")
nf = words(filmed)
rules = system("test -f ".dir."/instrument_vs_detector.tsv && awk -F'\t' '!/^#/ && $2 != \"detector\" && !seen[$2]++ {print $2}' ".dir."/instrument_vs_detector.tsv | tr '\n' ' '")
instrument(l, r) = system("awk -F'\t' '$1 == \"".l."\" && $2 == \"".r."\" {printf \"%.0f%% of the time, %d bursts\", 100*$5, $6}' ".dir."/instrument_vs_detector.tsv")

do for [term in "pngcairo svg"] {
  ext = (term eq "svg") ? "svg" : "png"
  # figs. 6.1-6.3, 6.5: the flux series, one panel per run with a tracer, the burst level dashed
  h = 180*(n > 0 ? n : 1)
  if (term eq "svg") { set terminal svg size 900,h dynamic } else { set terminal pngcairo size 900,h }
  set termoption noenhanced
  set output dir.'/flux_series.'.ext
  set multiplot layout (n > 0 ? n : 1),1 title "flux series, bed at rest, no trigger (thesis figs. 6.1-6.3, 6.5)"
  set xlabel "t (s)"; set ylabel "q (kg/(m s))"; unset key; set format y "%.1e"
  do for [i = 1:n] {
    l = word(labels, i)
    set title about(l)
    set ytics autofreq; set ytics scale 1
    stats dir.'/series/'.l.'.tsv' using 2 nooutput
    set ytics (0, STATS_max/2, STATS_max)
    plot dir.'/series/'.l.'.tsv' using 1:2 with steps lw 1, (level ne "" ? real(level) : 1/0) with lines dt 2 lc rgb "grey"
  }
  unset multiplot
  set format y "%g"; set ytics autofreq

  # the tunnel's instrument against the detector: the sheet's white pixels (left) and the airborne
  # flux (right) of each filmed run, the bursts of each rule as bands under the curves (top band:
  # the detector; then each jump rule of instrument_vs_detector.tsv)
  if (nf > 0) {
    h = 330*nf
    if (term eq "svg") { set terminal svg size 1000,h dynamic } else { set terminal pngcairo size 1000,h }
    set termoption noenhanced
    set output dir.'/instrument_vs_detector.'.ext
    set multiplot layout nf,1 title "the tunnel's instrument (laser sheet, white pixels every 0.04 s) against the flux detector"
    set xlabel "t (s)"; set ylabel "white pixels"; set y2label "q airborne (kg/(m s))"; set y2tics; set ytics nomirror
    set key below horizontal; set format y2 "%.0e"
    nr = words(rules)
    do for [i = 1:nf] {
      l = word(filmed, i)
      f = dir.'/laser_sheet/'.l.'.tsv'
      set yrange [*:*]; set y2range [*:*]  # stats sees only the points inside the ranges set
      stats f using 2 nooutput
      top = STATS_max > 0 ? STATS_max : 1
      stats f using 4 nooutput
      qtop = STATS_max > 0 ? STATS_max : 1.0  # 1.0: gnuplot divides integers as integers (1/2 = 0)
      band = 0.07
      set yrange [-(nr + 1.5)*band*top:1.05*top]; set y2range [-(nr + 1.5)*band*qtop:1.05*qtop]
      set ytics 0, (top > 400 ? 200 : top > 150 ? 50 : 20); set y2tics 0, qtop/2.0
      set title about(l)
      plot f using 1:2 with steps lw 1.5 lc rgb "black" title "white pixels", \
           f using 1:4 axes x1y2 with steps lw 1.5 lc rgb "blue" title "q", \
           f using 1:(column(5 + nr) > 0 ? -band*top : 1/0) with points pt 5 ps 0.7 lc rgb "blue" title "detector", \
           for [j = 1:nr] f using 1:(column(4 + j) > 0 ? -(j + 1)*band*top : 1/0) with points pt 5 ps 0.7 lc j + 2 \
             title word(rules, j).": ".instrument(l, word(rules, j))
    }
    unset multiplot
    set yrange [*:*]; set y2range [*:*]; unset y2tics; unset y2label; set ytics mirror autofreq; set format y2 "%g"
    set key default
  }

  if (term eq "svg") { set terminal svg size 800,560 dynamic } else { set terminal pngcairo size 800,560 }
  set termoption noenhanced
  # the regime map over (u*/u*_t, <eps>): 0 none, 1 intermittent, 2 continuous
  set output dir.'/regime_map.'.ext
  set title "regimes (fraction of time in bursts: none < 5%, continuous >= 90%)"
  set xlabel "u* / u*_t (u*_t of this model)"; set ylabel "<eps> (m^2/s^3)"; set logscale y; set key outside right
  set format y "%g"; set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1
  # the runs without tracer (<eps> = 0, off the log axis) on a row of their own, a third of the
  # lowest <eps> of the map
  lowest = real(system("awk -F'\t' '!/^#/ && NF > 1 && $4 > 0 && (m == \"\" || $4 < m) {m = $4} END {print (m == \"\" ? 0.001 : m)}' ".dir."/regime_map.tsv"))
  off_row = lowest/3.0
  set ytics add ("no tracer" off_row)
  at(eps) = eps > 0 ? eps : off_row
  plot dir.'/regime_map.tsv' using 3:(strcol(8) eq "none" ? at($4) : 1/0) with points pt 6 ps 2 lc rgb "grey" title "none", \
       '' using 3:(strcol(8) eq "intermittent" ? at($4) : 1/0) with points pt 9 ps 2 lc rgb "orange" title "intermittent", \
       '' using 3:(strcol(8) eq "continuous" ? at($4) : 1/0) with points pt 7 ps 2 lc rgb "red" title "continuous"
  unset logscale y; set offsets 0, 0, 0, 0; set ytics autofreq

  # fig. 6.4: the mean flux against u* for each <eps> (the flux's time mean after the transient)
  set output dir.'/flux_vs_u_star.'.ext
  set title "mean flux against u* (thesis fig. 6.4)"
  set xlabel "u* (m/s)"; set ylabel "q (kg/(m s))"; set logscale y; set key top left
  eps = system("awk -F'\t' '!/^#/ && NF > 1 {print $4 + 0}' ".dir."/bursts.tsv | sort -gu | tr '\n' ' '")
  plot for [e in eps] sprintf("< awk -F'\t' '!/^#/ && $4 == %s && $5 == 0.65 && $6 > 0' %s/bursts.tsv | sort -g -k2", e, dir) \
       using 2:6 with linespoints title "<eps> = ".e
  unset logscale y

  # fig. 6.6: the mean flux against <eps> for each e (at one u*: the lines of the restitution grids)
  set output dir.'/flux_vs_dissipation.'.ext
  set title "mean flux against <eps> for each e (thesis fig. 6.6)"
  set xlabel "<eps> (m^2/s^3)"; set ylabel "q (kg/(m s))"; set logscale xy; set key top left
  es = system("awk -F'\t' '!/^#/ && NF > 1 {print $5 + 0}' ".dir."/bursts.tsv | sort -gu | tr '\n' ' '")
  us = system("awk -F'\t' '!/^#/ && NF > 1 {printf \"%.4f\\n\", $2}' ".dir."/bursts.tsv | sort -gu | tr '\n' ' '")
  plot for [e in es] for [u in us] sprintf("< awk -F'\t' '!/^#/ && $5 == %s && sprintf(\"%%.4f\", $2) == \"%s\" && $4 > 0 && $6 > 0' %s/bursts.tsv | sort -g -k4", e, u, dir) \
       using 4:6 with linespoints title "e = ".e.", u* = ".u
  unset logscale xy
}
