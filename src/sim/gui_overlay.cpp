#include "swarmdrive/sim/gui_overlay.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sim {
namespace {

// Drawing order: SUMO draws roads at layer 0 and vehicles above 10; the swarm goes on top.
constexpr int kAreaLayer = 5;
constexpr int kInitialLayer = 30;
constexpr int kFinalLayer = 31;
constexpr int kChosenLayer = 32;
const sumo::Rgba kAreaColor{60, 60, 200, 255};
const sumo::Rgba kInitialColor{255, 140, 0, 255};  ///< orange, as in the paper's figures
const sumo::Rgba kFinalColor{30, 170, 40, 255};    ///< green
const sumo::Rgba kChosenColor{20, 90, 255, 255};   ///< blue

std::vector<geometry::Vec2> points_of(const std::vector<geometry::Pose2>& poses) {
  std::vector<geometry::Vec2> out;
  out.reserve(poses.size());
  for (const auto& p : poses) {
    out.emplace_back(p.x, p.y);
  }
  return out;
}

}  // namespace

GuiOverlay::GuiOverlay(sumo::Bridge& bridge, std::string ego, GuiOverlayOptions options)
    : bridge_(bridge), ego_(std::move(ego)), options_(std::move(options)) {
  if (!options_.screenshot_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options_.screenshot_dir, ec);
    if (ec || !std::filesystem::is_directory(options_.screenshot_dir)) {
      throw InputError("--screenshots " + options_.screenshot_dir + ": cannot create the folder (" +
                       ec.message() + ")");
    }
  }
  if (options_.screenshot_every < 1) {
    throw InputError("--screenshot-every: expected an integer >= 1, got " +
                     std::to_string(options_.screenshot_every));
  }
}

void GuiOverlay::draw_swarm(const std::vector<std::vector<geometry::Pose2>>& swarm,
                            const char* prefix, const sumo::Rgba& color, int layer,
                            std::size_t& drawn) {
  std::size_t n = 0;
  for (const auto& poses : swarm) {
    if (poses.size() < 2) {
      continue;
    }
    bridge_.draw_shape(std::string(prefix) + std::to_string(n), points_of(poses), color, false,
                       0.15, layer);
    ++n;
  }
  for (std::size_t i = n; i < drawn; ++i) {  // fewer particles than last cycle
    bridge_.remove_shape(std::string(prefix) + std::to_string(i));
  }
  drawn = n;
}

void GuiOverlay::draw_area(const std::vector<geometry::Polygon>& area) {
  std::size_t rings = 0;
  for (const auto& ring : area) {
    if (ring.vertices.size() < 3) {
      continue;
    }
    auto pts = ring.vertices;
    pts.push_back(pts.front());  // closed outline
    bridge_.draw_shape("swarmdrive_area_" + std::to_string(rings++), pts, kAreaColor, false, 0.1,
                       kAreaLayer);
  }
  for (std::size_t i = rings; i < area_drawn_; ++i) {
    bridge_.remove_shape("swarmdrive_area_" + std::to_string(i));
  }
  area_drawn_ = rings;
  area_ = area;
}

void GuiOverlay::draw(const world::Snapshot& snapshot, const planner::Plan& plan, int cycle) {
  if (!tracking_ && bridge_.gui()) {
    bridge_.gui_track(ego_, options_.zoom_percent);
    tracking_ = true;
  }
  // The world builder keeps the area while its lanes stay the same: resend it only on a change.
  const bool area_changed =
      snapshot.area.rings.size() != area_.size() ||
      !std::equal(area_.begin(), area_.end(), snapshot.area.rings.begin(),
                  [](const auto& a, const auto& b) { return a.vertices == b.vertices; });
  if (area_changed) {
    draw_area(snapshot.area.rings);
  }
  draw_swarm(plan.initial_swarm, "swarmdrive_initial_", kInitialColor, kInitialLayer,
             initial_drawn_);
  draw_swarm(plan.final_swarm, "swarmdrive_final_", kFinalColor, kFinalLayer, final_drawn_);
  if (plan.trajectory.poses.size() >= 2) {
    bridge_.draw_shape("swarmdrive_chosen", points_of(plan.trajectory.poses), kChosenColor, false,
                       0.45, kChosenLayer);
  }
  if (!options_.screenshot_dir.empty() && bridge_.gui() && cycle % options_.screenshot_every == 0) {
    char name[32];
    std::snprintf(name, sizeof name, "cycle_%06d.png", cycle);
    bridge_.gui_screenshot((std::filesystem::path(options_.screenshot_dir) / name).string());
    ++screenshots_;
  }
}

}  // namespace swarmdrive::sim
