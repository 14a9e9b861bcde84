#include "attitude/plots.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "attitude/geometry.hpp"
#include "attitude/report.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"

namespace boomtab::att {

namespace {

// OCS tilt angles (deg) of direction m.
Eigen::Vector2d tilt_of(const Eigen::Vector3d& m) {
  return Eigen::Vector2d(std::atan2(m.x(), m.z()), std::atan2(m.y(), m.z())) * kDegPerRad;
}

// OCS tilt angles (deg) of the direction at gnomonic coordinates y of the file's frame.
Eigen::Vector2d tilt_deg(const Estimate& e, const Eigen::Vector2d& y) {
  return tilt_of((e.ref + y.x() * e.e1 + y.y() * e.e2).normalized());
}

// The direction at coordinates y of segment s's own frame.
Eigen::Vector3d seg_dir(const Segment& s, const Eigen::Vector2d& y) {
  return (s.ref + y.x() * s.e1 + y.y() * s.e2).normalized();
}

Eigen::Vector2d coords(const Estimate& e, const Eigen::Vector3d& v) {
  const double z = v.dot(e.ref);
  return Eigen::Vector2d(v.dot(e.e1) / z, v.dot(e.e2) / z);
}

struct TimeAxis {
  double scale = 1;  // seconds per unit
  std::string label;
};

TimeAxis time_axis(const Estimate& e) {
  if (e.span_s < 3000) return {1, "time since the first sample (s)"};
  if (e.span_s < 3 * 86400) return {3600, "time since the first sample (h)"};
  return {86400, "time since the first sample (days)"};
}

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Event and disturbance markers: gnuplot arrows from the bottom to the top.
std::string markers(const Estimate& e, const TimeAxis& ta) {
  std::string s = "unset arrow\n";
  for (const auto& v : e.events)
    s += "set arrow from " + num(v.time_s / ta.scale) + ", graph 0 to " + num(v.time_s / ta.scale) +
         ", graph 1 nohead lw 2 lc rgb '#d62728' front\n";
  for (const auto& v : e.disturbances)
    s += "set arrow from " + num(v.time_s / ta.scale) + ", graph 0 to " + num(v.time_s / ta.scale) +
         ", graph 1 nohead lw 1.5 dt 2 lc rgb '#ff7f0e' front\n";
  return s;
}

void spin_axis_plot(const std::string& dir, const Estimate& e, const TimeAxis& ta,
                    std::string* gp) {
  std::string tr = "# t tilt_x_deg tilt_y_deg (body-frame direction of H)\n";
  for (const auto& p : e.track) {
    const Eigen::Vector2d a = tilt_of(p.dir);
    tr += num(p.t / ta.scale) + " " + num(a.x()) + " " + num(a.y()) + "\n";
  }
  io::write_file_atomic(dir + "/attitude_track.dat", tr);
  std::string wd = "# t axis_tilt_x_deg axis_tilt_y_deg nutation_deg fitted_deg floor_deg\n";
  for (const auto& w : e.windows) {
    if (!w.usable) continue;
    const Eigen::Vector2d a = tilt_deg(e, w.axis);
    wd += num(w.t / ta.scale) + " " + num(a.x()) + " " + num(a.y()) + " " + num(w.nutation_deg) +
          " " + num(w.fitted_deg) + " " + num(w.floor_deg) + "\n";
  }
  io::write_file_atomic(dir + "/attitude_windows.dat", wd);
  std::string sg = "# t tilt_x_deg tilt_y_deg three_sigma_x_deg three_sigma_y_deg\n";
  for (const auto& s : e.segments) {
    const Eigen::Vector2d a = tilt_of(s.mpa);
    for (double t : {s.t_start, s.t_end})
      sg += num(t / ta.scale) + " " + num(a.x()) + " " + num(a.y()) + " " +
            num(3 * s.sigma_deg[0]) + " " + num(3 * s.sigma_deg[1]) + "\n";
    sg += "\n\n";
  }
  io::write_file_atomic(dir + "/attitude_segments.dat", sg);
  *gp += io::gnuplot_set_output("attitude_spin_axis.png") + "set multiplot layout 2,1 title '" +
         std::string("spin axis in the body frame (direction of the angular momentum), ") +
         "segments and events (red: event, orange dashed: nutation without an MPA change)'\n" +
         markers(e, ta) + "set xlabel '" + ta.label + "'\n";
  for (int c = 0; c < 2; ++c) {
    const std::string col = c == 0 ? "2" : "3", ax = c == 0 ? "x" : "y";
    *gp += "set ylabel 'OCS tilt " + ax +
           " (deg)'\n"
           "plot 'attitude_track.dat' u 1:" +
           col +
           " w d lc rgb '#aaaaaa' t 'samples', "
           "'attitude_windows.dat' u 1:" +
           col +
           " w p pt 7 ps 0.35 lc rgb '#1f77b4' t 'window mean', "
           "'attitude_segments.dat' u 1:" +
           col + " w l lw 3 lc rgb '#2ca02c' t 'segment MPA'\n";
  }
  *gp += "unset multiplot\n";
}

void nutation_plot(const Estimate& e, const TimeAxis& ta, std::string* gp) {
  // The unit of the time axis, from its label "... (h)".
  const std::string unit =
      ta.label.substr(ta.label.rfind('(') + 1, ta.label.size() - ta.label.rfind('(') - 2);
  std::string fits;
  for (const auto& n : e.nutations) {
    char b[160];
    std::snprintf(b, sizeof b, "%s%s at %.4g %s: %.3g deg, tau %.4g s", fits.empty() ? "" : "; ",
                  n.kind.c_str(), n.onset_s / ta.scale, unit.c_str(), n.amplitude_deg, n.tau_s);
    fits += b;
  }
  *gp += markers(e, ta) + io::gnuplot_set_output("attitude_nutation.png") +
         "set logscale y\nset format y '%g'\n"
         "set title 'nutation half-angle, RMS per window (fits: " +
         (fits.empty() ? std::string("none") : fits) + ")'\nset xlabel '" + ta.label +
         "'\nset ylabel 'nutation half-angle (deg)'\n"
         "plot 'attitude_windows.dat' u 1:($4>0?$4:1/0) w p pt 7 ps 0.45 lc rgb '#1f77b4' "
         "t 'measured (noise removed)', "
         "'' u 1:($5>$6/100?$5:1/0) w l lw 2 lc rgb '#000000' t 'fitted decay', "
         "'' u 1:6 w l dt 2 lc rgb '#777777' t 'noise floor of one window'\n"
         "unset logscale y\nset format y '%g'\n";
}

// 3-sigma ellipse (Mahalanobis 3) of covariance C (OCS tilt, rad^2), arcsec.
std::string ellipse(const Eigen::Matrix2d& C) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  std::string s;
  for (int k = 0; k <= 120; ++k) {
    const double a = 2 * kPi * k / 120;
    const Eigen::Vector2d u(std::cos(a) * std::sqrt(std::max(0.0, es.eigenvalues()(0))),
                            std::sin(a) * std::sqrt(std::max(0.0, es.eigenvalues()(1))));
    const Eigen::Vector2d p = 3 * es.eigenvectors() * u * kArcsecPerRad;
    s += num(p.x()) + " " + num(p.y()) + "\n";
  }
  return s + "\n\n";
}

void mpa_plot(const std::string& dir, const Estimate& e, const std::vector<Eigen::Vector3d>& truth,
              std::string* gp) {
  const size_t n = std::min<size_t>(e.segments.size(), 4);
  *gp += "unset arrow\n" + io::gnuplot_set_output("attitude_mpa.png") +
         "set size ratio -1\n"
         "set multiplot layout 1," +
         std::to_string(n) +
         " title 'MPA estimates with 3-sigma ellipses (solid: random part; dashed: with the "
         "alignment floor); offsets from each estimate'\n"
         "set xlabel 'OCS tilt x offset (arcsec)'\nset ylabel 'OCS tilt y offset (arcsec)'\n";
  for (size_t k = 0; k < n; ++k) {
    const Segment& s = e.segments[k];
    // Covariance in OCS tilt angles: J C J^T with J = d tilt / d mu.
    Eigen::Matrix2d J;
    const double h = 1e-7;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      d(c) = h;
      J.col(c) =
          (tilt_of(seg_dir(s, s.mu + d)) - tilt_of(seg_dir(s, s.mu - d))) / (2 * h) / kDegPerRad;
    }
    const double A = e.alignment_sigma_deg / kDegPerRad;
    const Eigen::Matrix2d Cr = J * s.cov * J.transpose();
    const std::string f = "attitude_mpa_" + std::to_string(k + 1) + ".dat";
    std::string data = ellipse(Cr) + ellipse(Cr + A * A * Eigen::Matrix2d::Identity());
    if (k < truth.size()) {
      const Eigen::Vector2d d = (tilt_of(truth[k]) - tilt_of(s.mpa)) / kDegPerRad * kArcsecPerRad;
      data += num(d.x()) + " " + num(d.y()) + "\n";
    }
    io::write_file_atomic(dir + "/" + f, data);
    const Eigen::Vector2d a = tilt_of(s.mpa);
    char t[200];
    std::snprintf(t, sizeof t, "segment %zu: tilt (%.5f, %.5f) deg", k + 1, a.x(), a.y());
    *gp += std::string("set title '") + t + "'\nplot '" + f +
           "' index 0 w l lw 2 lc rgb '#1f77b4' t 'random, 3 sigma', '' index 1 w l dt 2 lw 2 "
           "lc rgb '#ff7f0e' t 'with floor', '+' u (0):(0) every ::0::0 w p pt 7 ps 1 lc rgb "
           "'black' t 'estimate'" +
           (k < truth.size() ? ", '' index 2 w p pt 2 ps 2 lw 2 lc rgb '#d62728' t 'truth'" : "") +
           "\n";
  }
  *gp += "unset multiplot\nset size noratio\n";
}

}  // namespace

std::vector<std::string> write_attitude_plots(const Estimate& e, const std::string& dir,
                                              const std::vector<Eigen::Vector3d>& truth) {
  std::filesystem::create_directories(dir);
  {
    // The data files and the script go into `dir` by the names the script
    // uses; gnuplot runs there (io/gnuplot.hpp), this process never moves.
    const TimeAxis ta = time_axis(e);
    std::string gp = std::string(io::kGnuplotPrologue) +
                     "set terminal pngcairo size 1100,700 font 'sans,10' noenhanced\nset grid\n"
                     "set datafile missing 'NaN'\nset key top right\n";
    spin_axis_plot(dir, e, ta, &gp);
    nutation_plot(e, ta, &gp);
    gp += "set terminal pngcairo size " +
          std::to_string(380 * std::min<size_t>(4, std::max<size_t>(1, e.segments.size())) + 120) +
          ",520 font 'sans,10' noenhanced\n";
    mpa_plot(dir, e, truth, &gp);
    io::write_file_atomic(dir + "/attitude_plots.gp", gp);
    io::run_gnuplot("attitude --plots", dir, "attitude_plots.gp",
                    {"attitude_spin_axis.png", "attitude_nutation.png", "attitude_mpa.png"});
  }
  return {dir + "/attitude_spin_axis.png", dir + "/attitude_nutation.png",
          dir + "/attitude_mpa.png"};
}

}  // namespace boomtab::att
