// Exploration benchmarks (results and commands: docs/benchmarks.md). The state: a mid-mission map,
// the project's office (data/maps/office.yaml) explored for 60 simulated seconds by the nearest-
// frontier planner (deterministic), and, when ../shared/data is present, the dungeon map
// medium_img_1 after 40 s.
//   BM_Footprint*: collision queries at 1024 seeded random poses of the map view: the distance
//     field (the planners' check) vs FCL for the disc, FCL for a rectangle; BM_FclBuild: building
//     FCL's broad phase for the view (what a planner would pay per cycle).
//   BM_MapViewAndFrontiers: one cycle's view and frontier detection.
//   BM_PathSearch: Dijkstra from the robot over the configuration space.
//   BM_MctsPlan: one 1,000-iteration Pareto-MCTS plan (fresh tree, no wall-clock cap).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>

#include "hilbert_explorer/explore/footprint_checker.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mission/mission.h"

namespace he = hilbert_explorer;

namespace {

constexpr int kPoses = 1024;
constexpr std::uint64_t kPoseSeed = 42;

struct MidMission {
  std::unique_ptr<he::Mission> mission;
  bool ok = false;
};

const MidMission& midMission(const std::string& which) {
  static std::map<std::string, MidMission> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return it->second;
  MidMission m;
  std::string path;
  double seconds = 60.0;
  he::MapImageOptions o;
  o.resolution_m = 0.1;
  if (which == "office") {
    path = std::string(HE_PROJECT_DATA_DIR) + "/maps/office.yaml";
  } else {
    path = std::string(HE_SHARED_DATA_DIR) + "/maps/dungeon/medium_img_1.png";
    seconds = 40.0;
  }
  try {
    auto world = std::make_shared<const he::GroundTruthGrid>(he::loadMap(path, o));
    he::MissionConfig c;
    c.planner = "nearest-frontier";
    c.max_time_s = seconds;
    m.mission = std::make_unique<he::Mission>(world, c);
    m.mission->run();
    m.ok = true;
  } catch (const std::exception&) {
    m.ok = false;
  }
  return cache.emplace(which, std::move(m)).first->second;
}

std::vector<he::Pose2> randomPoses(const he::MapView& v) {
  std::mt19937_64 rng(kPoseSeed);
  const he::GridGeometry& g = v.geometry();
  std::uniform_real_distribution<double> ux(g.origin_x_m, g.origin_x_m + g.widthM()), uy(g.origin_y_m, g.origin_y_m + g.heightM());
  std::uniform_real_distribution<double> ua(-he::kPi, he::kPi);
  std::vector<he::Pose2> out;
  for (int k = 0; k < kPoses; ++k) out.push_back({ux(rng), uy(rng), ua(rng)});
  return out;
}

bool skip(benchmark::State& state, const MidMission& m) {
  if (m.ok) return false;
  state.SkipWithError("map absent (the dungeon maps are in ../shared/data, present in CI)");
  return true;
}

void footprint(benchmark::State& state, const std::string& which, const std::string& checker) {
  const MidMission& m = midMission(which);
  if (skip(state, m)) return;
  const he::MapView& view = *m.mission->explorer().lastView();
  he::Footprint fp;
  fp.radius_m = view.config().safetyRadiusM();
  if (checker == "fcl-rectangle") fp.shape = he::Footprint::Shape::kRectangle;
  std::unique_ptr<he::FootprintChecker> c;
  if (checker == "distance-field") c = std::make_unique<he::DistanceFieldChecker>(view, fp);
  else c = std::make_unique<he::FclFootprintChecker>(view.blockedMask(), fp);
  const auto poses = randomPoses(view);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += c->collides(poses[i]) ? 1 : 0;
    i = (i + 1) % poses.size();
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void fclBuild(benchmark::State& state, const std::string& which) {
  const MidMission& m = midMission(which);
  if (skip(state, m)) return;
  const he::MapView& view = *m.mission->explorer().lastView();
  he::Footprint fp;
  for (auto _ : state) {
    he::FclFootprintChecker c(view.blockedMask(), fp);
    benchmark::DoNotOptimize(c.numBoxes());
  }
}

void viewAndFrontiers(benchmark::State& state, const std::string& which) {
  const MidMission& m = midMission(which);
  if (skip(state, m)) return;
  const he::Explorer& e = m.mission->explorer();
  for (auto _ : state) {
    const he::MapView v(e.map().map(), &e.frontierMemory(), e.config().view);
    benchmark::DoNotOptimize(he::detectFrontiers(v, e.config().frontiers).frontiers.size());
  }
}

void pathSearch(benchmark::State& state, const std::string& which) {
  const MidMission& m = midMission(which);
  if (skip(state, m)) return;
  const he::MapView& view = *m.mission->explorer().lastView();
  for (auto _ : state) {
    const he::PathSearch s(view, m.mission->sim().pose().position());
    benchmark::DoNotOptimize(s.hasStart());
  }
}

void mctsPlan(benchmark::State& state, const std::string& which) {
  const MidMission& m = midMission(which);
  if (skip(state, m)) return;
  const he::MapView& view = *m.mission->explorer().lastView();
  const he::FrontierSet& f = *m.mission->explorer().lastFrontiers();
  he::PlannerSettings ps;
  ps.mcts.mcts.reuse_tree = false;
  ps.mcts.max_plan_s = 0.0;
  auto planner = he::makePlanner("pareto-mcts", ps, he::UnicycleLimits());
  const he::GoalBlacklist bl;
  for (auto _ : state) {
    const he::PlanningContext ctx(view, f, m.mission->sim().pose(), 0.0, he::PathSearchConfig(), bl, nullptr, 0.0, false);
    benchmark::DoNotOptimize(planner->plan(ctx).kind);
  }
  state.counters["tree_nodes"] = static_cast<double>(dynamic_cast<he::MctsPlanner&>(*planner).lastSearch().tree_nodes);
}

}  // namespace

BENCHMARK_CAPTURE(footprint, office_distance_field, std::string("office"), std::string("distance-field"));
BENCHMARK_CAPTURE(footprint, office_fcl_disc, std::string("office"), std::string("fcl-disc"));
BENCHMARK_CAPTURE(footprint, office_fcl_rectangle, std::string("office"), std::string("fcl-rectangle"));
BENCHMARK_CAPTURE(fclBuild, office, std::string("office"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(viewAndFrontiers, office, std::string("office"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pathSearch, office, std::string("office"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mctsPlan, office, std::string("office"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(footprint, dungeon_distance_field, std::string("dungeon"), std::string("distance-field"));
BENCHMARK_CAPTURE(footprint, dungeon_fcl_disc, std::string("dungeon"), std::string("fcl-disc"));
BENCHMARK_CAPTURE(mctsPlan, dungeon, std::string("dungeon"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(viewAndFrontiers, dungeon, std::string("dungeon"))->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
