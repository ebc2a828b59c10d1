// toponav bench triangulate: the plane-sweep triangulation of large room outlines against ear
// clipping on the same outlines (random stars and combs of n corners), with the growth exponent
// of each between successive sizes (1 for linear, about 1.1 for n log n, 2 or 3 for ear clipping).
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>

#include "app/commands.h"
#include "core/assets/polygon.h"
#include "core/assets/sweep_triangulation.h"
#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/common/stopwatch.h"

namespace toponav::app {

namespace {

using assets::Triangulator;

std::vector<Vec2> randomStar(int n, std::uint64_t seed) {
  RandomStream rng(seed, "bench-triangulate");
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n, r = rng.uniform(2.0, 6.0);  // metres
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

// A corridor with rooms off both sides: every second room opens downwards, so the sweep meets
// many split and merge corners. About n corners.
std::vector<Vec2> combOutline(int n) {
  const int rooms = std::max(1, n / 8);
  std::vector<Vec2> p{{0, 0}};
  for (int k = 0; k < rooms; ++k) {  // the rooms below, left to right
    const double x = 3.0 * k;
    p.insert(p.end(), {{x + 1, 0}, {x + 1, -4}, {x + 2.5, -4}, {x + 2.5, 0}});
  }
  p.push_back({3.0 * rooms + 1, 0});
  p.push_back({3.0 * rooms + 1, 2});
  for (int k = rooms - 1; k >= 0; --k) {  // the rooms above, right to left
    const double x = 3.0 * k;
    p.insert(p.end(), {{x + 2.5, 2}, {x + 2.5, 6}, {x + 1, 6}, {x + 1, 2}});
  }
  p.push_back({0, 2});
  return p;
}

// Milliseconds to triangulate p; `area` gets the area the triangles cover.
double millis(const std::vector<Vec2>& p, Triangulator how, double* area) {
  const auto t0 = SteadyClock::now();
  const auto tris = assets::triangulatePolygon(p, nullptr, how);
  const double ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
  *area = 0;
  for (const auto& t : tris) *area += 0.5 * std::abs(assets::cross2(p[t[0]], p[t[1]], p[t[2]]));
  return ms;
}

struct Row {
  std::string shape;
  int n = 0;
  double sweepMs = 0, earMs = 0;
};

int run(const std::vector<int>& sizes, int repeats, const std::string& json) {
  std::cout << "bench triangulate: median of " << repeats
            << " repeats; sweep and ear clipping alternate on the same outline\n"
            << std::setw(6) << "shape" << std::setw(7) << "n" << std::setw(12) << "sweep ms"
            << std::setw(12) << "ear ms" << std::setw(10) << "ear/sweep" << std::setw(14)
            << "sweep growth" << std::setw(12) << "ear growth\n";
  Json out = Json::array();
  for (const std::string shape : {"star", "comb"}) {
    std::optional<Row> previous;
    for (int n : sizes) {
      const auto p = shape == "star" ? randomStar(n, 2026) : combOutline(n);
      if (!assets::isSimplePolygon(p)) {  // it would fall back to ear clipping
        std::cerr << "bench triangulate: the " << shape << " of " << n
                  << " corners is not simple\n";
        return 1;
      }
      std::vector<double> sweep, ear;
      double bySweep = 0, byEar = 0;
      for (int r = 0; r < repeats; ++r) {
        sweep.push_back(millis(p, Triangulator::Auto, &bySweep));
        ear.push_back(millis(p, Triangulator::EarClipping, &byEar));
      }
      const double area = std::abs(assets::signedArea(p));
      if (std::abs(bySweep - area) > 1e-9 * area || std::abs(byEar - area) > 1e-9 * area) {
        std::cerr << "bench triangulate: " << shape << " of " << p.size() << " corners, area "
                  << area << " m²: the sweep covers " << bySweep << ", ear clipping " << byEar
                  << "\n";
        return 1;
      }
      Row row{shape, static_cast<int>(p.size()), median(sweep), median(ear)};
      auto growth = [&](double now, double before) {
        return previous ? std::log(now / before) / std::log(double(row.n) / previous->n) : NAN;
      };
      const double gs = growth(row.sweepMs, previous ? previous->sweepMs : 0);
      const double ge = growth(row.earMs, previous ? previous->earMs : 0);
      std::cout << std::fixed << std::setw(6) << shape << std::setw(7) << row.n
                << std::setprecision(3) << std::setw(12) << row.sweepMs << std::setw(12)
                << row.earMs << std::setprecision(1) << std::setw(10) << row.earMs / row.sweepMs
                << std::setprecision(2) << std::setw(14) << gs << std::setw(12) << ge << "\n";
      out.push_back({{"shape", shape},
                     {"corners", row.n},
                     {"sweepMs", row.sweepMs},
                     {"earClippingMs", row.earMs},
                     {"sweepGrowth", std::isfinite(gs) ? Json(gs) : Json()},
                     {"earClippingGrowth", std::isfinite(ge) ? Json(ge) : Json()}});
      previous = row;
    }
  }
  if (!json.empty()) writeJsonFile(json, out);
  return 0;
}

}  // namespace

Command addBenchTriangulate(CLI::App& bench) {
  auto* sub = bench.add_subcommand(
      "triangulate", "Room-outline triangulation: plane sweep vs. ear clipping, by size");
  auto sizes = std::make_shared<std::vector<int>>(std::vector<int>{256, 512, 1024, 2048, 4096});
  auto repeats = std::make_shared<int>(5);
  auto json = std::make_shared<std::string>();
  sub->add_option("--sizes", *sizes, "outline corners")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(8, 16384));
  addRepeats(sub, *repeats);
  sub->add_option("--json", *json, "also write the results as JSON");
  return {sub, [=] { return run(*sizes, *repeats, *json); }};
}

}  // namespace toponav::app
