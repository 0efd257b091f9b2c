// tube.cpp — see tube.hpp.
#include "detfrac/gas/tube.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace detfrac::gas {

double crossing_time(const std::vector<double>& t, const std::vector<double>& x, double xt) {
  for (std::size_t k = 1; k < x.size(); ++k)
    if (x[k] >= xt && x[k - 1] < xt)
      return t[k - 1] + (t[k] - t[k - 1]) * (xt - x[k - 1]) / (x[k] - x[k - 1]);
  return x.empty() || x.front() < xt ? -1.0 : t.front();
}

Problem tube_problem(const TubeSpec& s) {
  Problem pb;
  pb.eos = s.eos;
  pb.reaction = s.reaction;
  pb.x0_m = 0;
  pb.x1_m = s.length_m;
  pb.cells = std::max(4, static_cast<int>(std::lround(s.length_m / s.dx_m)));
  pb.cfl = s.cfl;
  pb.left.kind = Boundary::wall;
  pb.right.kind = Boundary::transmissive;
  const double p_ign = s.ignition_pressure_factor * s.cj.p_Pa;
  const double x_ign = s.ignition_length_m, rho0 = s.rho0_kg_m3, p0 = s.p0_Pa;
  if (s.ignition_similarity) {
    // reference_data.md §3 at t0 = x_ign / U, the front at x_ign; ρ = ρ_CJ (p/p_CJ)^(1/γ), as the wave
    // behind the front is isentropic from the CJ state.
    const load::CjTaylor tz{s.cj.U_m_s, s.cj.p_Pa, s.eos.gamma, p0};
    const double g = s.eos.gamma, t0_s = x_ign / s.cj.U_m_s;
    const double rho_cj = s.cj.rho_kg_m3, p_cj = s.cj.p_Pa;
    pb.initial = [=](double x) {
      if (x >= x_ign) return Prim{rho0, 0, p0, 1};
      const load::CjTaylor::State w = tz.state(x, t0_s);
      return Prim{rho_cj * std::pow(w.p_Pa / p_cj, 1 / g), w.u_m_s, w.p_Pa, 0};
    };
    return pb;
  }
  pb.initial = [=](double x) { return x < x_ign ? Prim{rho0, 0, p_ign, 0} : Prim{rho0, 0, p0, 1}; };
  return pb;
}

TubeResult run_tube(const TubeSpec& s) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Problem pb = tube_problem(s);
  auto solver = make_solver(s.scheme, pb);
  TubeResult r;
  r.cells = pb.cells;
  const double dx = s.length_m / pb.cells;
  r.fit_start_x_m = s.ignition_length_m + 20 * dx;
  r.station_x_m = s.station_x_m;
  const double pth = s.p0_Pa + 0.5 * (s.cj.p_Pa - s.p0_Pa);
  const double station_gap = s.station_x_m.size() > 1 ? s.station_x_m[1] - s.station_x_m[0] : dx;
  const double record_from_x = s.station_x_m.empty() ? 0 : s.station_x_m.front() - 3 * station_gap - 3 * dx;
  std::vector<double> row, st_prev, st_cur;
  double t_prev = 0;
  double next_record = -1, next_xt = 0, front_prev = 0;
  for (int i = 0; i < s.xt_points; ++i) r.xt_x_m.push_back((i + 0.5) * s.length_m / s.xt_points);
  auto sample = [&]() {
    const double t = solver->time_s();
    const double xf = solver->front_position(pth);
    r.front_t_s.push_back(t);
    r.front_x_m.push_back(xf);
    if (r.arrival_t_s < 0 && xf >= s.arrival_x_m) {
      // Interpolated between this sample and the last; at once if the ignition region already reaches it.
      const std::size_t n = r.front_t_s.size();
      r.arrival_t_s = n < 2 || xf <= front_prev
                          ? t
                          : t - (t - r.front_t_s[n - 2]) * (xf - s.arrival_x_m) / (xf - front_prev);
    }
    front_prev = xf;
    r.history_t_s.push_back(t);
    r.history_p_Pa.push_back(solver->pressure_at(s.history_x_m));
    for (std::size_t i = 0; i < solver->size(); ++i)
      if (solver->x(i) >= r.fit_start_x_m) r.peak_p_Pa = std::max(r.peak_p_Pa, solver->w(i).p);
    if (!s.station_x_m.empty() && next_record < 0 && xf >= record_from_x) next_record = t;
    const bool recording = r.arrival_t_s < 0 || next_record <= r.arrival_t_s + s.record_after_arrival_s +
                                                                   1e-9 * s.record_interval_s;
    if (next_record >= 0 && recording) {
      // Rows at exactly uniform times (linear in time between the steps around each), so the load's
      // lookup can index the table directly.
      st_cur.clear();
      for (double xs : s.station_x_m) st_cur.push_back(solver->pressure_at(xs));
      while (next_record <= t + 1e-9 * s.record_interval_s) {
        const double f = st_prev.empty() || t <= t_prev
                             ? 1.0
                             : std::clamp((next_record - t_prev) / (t - t_prev), 0.0, 1.0);
        r.table_t_s.push_back(next_record);
        for (std::size_t k = 0; k < st_cur.size(); ++k)
          row.push_back(st_prev.empty() ? st_cur[k] : st_prev[k] + f * (st_cur[k] - st_prev[k]));
        next_record = r.table_t_s.front() + static_cast<double>(r.table_t_s.size()) * s.record_interval_s;
      }
      std::swap(st_prev, st_cur);
      t_prev = t;
    }
    if (t >= next_xt - 1e-12 * s.xt_interval_s) {
      r.xt_t_s.push_back(t);
      for (double xs : r.xt_x_m) r.xt_p_Pa.push_back(solver->pressure_at(xs));
      next_xt += s.xt_interval_s;
    }
  };
  // The plateau is measured on a profile taken before the front leaves the tube (0.9 of its length).
  bool profile_taken = false;
  auto take_profile = [&]() {
    r.final_x_m.clear();
    r.final_p_Pa.clear();
    for (std::size_t i = 0; i < solver->size(); ++i) {
      r.final_x_m.push_back(solver->x(i));
      r.final_p_Pa.push_back(solver->w(i).p);
    }
    r.final_t_s = solver->time_s();
    r.final_front_x_m = solver->front_position(pth);
    double m = 0, mY = 0;
    r.unburnt_max_Y = 0;
    for (std::size_t i = 0; i < solver->size(); ++i) {
      if (solver->x(i) > r.final_front_x_m - kBurnCheckCells * dx) break;
      const Prim w = solver->w(i);
      const double dm = w.rho * solver->width(i);
      m += dm;
      mY += dm * w.Y;
      if (w.Y > r.unburnt_max_Y) {
        r.unburnt_max_Y = w.Y;
        r.unburnt_max_Y_x_m = solver->x(i);
      }
    }
    r.unburnt_behind_front = m > 0 ? mY / m : 0.0;
    profile_taken = true;
  };
  sample();
  while (solver->time_s() < s.end_time_s * (1 - 1e-12)) {
    if (!profile_taken && r.front_x_m.back() >= 0.9 * s.length_m) take_profile();
    if (r.arrival_t_s >= 0 && solver->time_s() >= r.arrival_t_s + s.after_arrival_s) break;
    const double dt = std::min(solver->stable_dt(), s.end_time_s - solver->time_s());
    solver->step(dt);
    sample();
  }
  // Rows were gathered time-major; the table is station-major (one row per station, as in the CSV).
  const std::size_t nt = r.table_t_s.size(), ns = s.station_x_m.size();
  r.table_p_Pa.resize(nt * ns);
  for (std::size_t j = 0; j < nt; ++j)
    for (std::size_t k = 0; k < ns; ++k) r.table_p_Pa[k * nt + j] = row[j * ns + k];
  if (!profile_taken) take_profile();
  r.steps = solver->steps();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

TubeFigures analyse(const TubeSpec& s, const TubeResult& r) {
  TubeFigures f;
  // Least-squares line through the front track between the fit start and 5 cells before the open end.
  const double x_hi = s.length_m - 5 * s.dx_m;
  double n = 0, st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t k = 0; k < r.front_t_s.size(); ++k) {
    const double t = r.front_t_s[k], x = r.front_x_m[k];
    if (x < r.fit_start_x_m || x > x_hi) continue;
    n += 1;
    st += t;
    sx += x;
    stt += t * t;
    stx += t * x;
  }
  if (n >= 3) {
    f.front_speed_m_s = (n * stx - st * sx) / (n * stt - st * st);
    const double b = (sx - f.front_speed_m_s * st) / n;
    f.front_origin_t_s = -b / f.front_speed_m_s;
  }
  for (double p : r.history_p_Pa) f.peak_pressure_Pa = std::max(f.peak_pressure_Pa, p);
  // Plateau from the profile.
  const double xf = r.final_front_x_m;
  double sum = 0, cnt = 0;
  for (std::size_t i = 0; i < r.final_x_m.size(); ++i)
    if (r.final_x_m[i] >= 0.05 * xf && r.final_x_m[i] <= 0.35 * xf) {
      sum += r.final_p_Pa[i];
      cnt += 1;
    }
  if (cnt > 0) {
    const double p3 = sum / cnt;
    f.plateau_pressure_Pa = p3;
    // Hinge fit over [0.05 xf, first x where p exceeds p3 + ¼(p_front − p3)]: p = p3 before x_e,
    // p3 + σ(x − x_e) after, σ by least squares for each candidate x_e; the smallest residual wins.
    double pfront = 0;
    for (double p : r.final_p_Pa) pfront = std::max(pfront, p);
    std::vector<double> xs, ps;
    for (std::size_t i = 0; i < r.final_x_m.size(); ++i) {
      if (r.final_x_m[i] < 0.05 * xf) continue;
      if (r.final_p_Pa[i] > p3 + 0.25 * (pfront - p3)) break;
      xs.push_back(r.final_x_m[i]);
      ps.push_back(r.final_p_Pa[i] - p3);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t e = 1; e + 2 < xs.size(); ++e) {
      double a = 0, b = 0, sse = 0;
      for (std::size_t i = e; i < xs.size(); ++i) {
        a += (xs[i] - xs[e]) * ps[i];
        b += (xs[i] - xs[e]) * (xs[i] - xs[e]);
      }
      const double sigma = b > 0 ? a / b : 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const double model = i < e ? 0 : sigma * (xs[i] - xs[e]);
        sse += (ps[i] - model) * (ps[i] - model);
      }
      if (sse < best) {
        best = sse;
        f.plateau_end_x_m = xs[e];
      }
    }
    const double t_eff = r.final_t_s - f.front_origin_t_s;
    if (t_eff > 0) f.plateau_end_speed_m_s = f.plateau_end_x_m / t_eff;
  }
  return f;
}

}  // namespace detfrac::gas
