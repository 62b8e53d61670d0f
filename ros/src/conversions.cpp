#include "hilbert_explorer_ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace hilbert_explorer_ros {
namespace {

geometry_msgs::Point point(const he::Point2& p, double z_m) {
  geometry_msgs::Point q;
  q.x = p.x_m;
  q.y = p.y_m;
  q.z = z_m;
  return q;
}

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker marker(const std::string& ns, int id, int type, const std::string& frame_id,
                                  const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

// The positions from a node's parent to the node: the parent's position, then the arc's samples
// (or the node's own position when the snapshot has no arc).
std::vector<he::Point2> arcOf(const he::SearchTreeSnapshot& tree, std::int32_t node) {
  const he::SearchTreeSnapshot::Node& n = tree.nodes[static_cast<std::size_t>(node)];
  std::vector<he::Point2> out;
  if (n.parent >= 0) out.push_back(tree.nodes[static_cast<std::size_t>(n.parent)].pose.position());
  if (n.arc.empty()) {
    out.push_back(n.pose.position());
  } else {
    out.insert(out.end(), n.arc.begin(), n.arc.end());
  }
  return out;
}

bool validNode(const he::SearchTreeSnapshot& tree, std::int32_t i) {
  return i >= 0 && static_cast<std::size_t>(i) < tree.nodes.size();
}

}  // namespace

nav_msgs::OccupancyGrid toOccupancyGridMsg(const he::OccupancyGrid& grid, const std::string& frame_id,
                                           const ros::Time& stamp) {
  const he::GridGeometry& g = grid.geometry;
  if (grid.data.size() != g.numCells()) {
    throw std::invalid_argument("toOccupancyGridMsg: " + std::to_string(grid.data.size()) + " values for a " +
                                std::to_string(g.size_x) + " x " + std::to_string(g.size_y) + " grid");
  }
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(g.resolution_m);
  msg.info.width = static_cast<std::uint32_t>(g.size_x);
  msg.info.height = static_cast<std::uint32_t>(g.size_y);
  msg.info.origin.position.x = g.origin_x_m;
  msg.info.origin.position.y = g.origin_y_m;
  msg.info.origin.orientation.w = 1.0;
  msg.data.assign(grid.data.begin(), grid.data.end());
  return msg;
}

he::OccupancyGrid scaledLayerGrid(const cv::Mat& layer, const cv::Mat& known, const he::GridGeometry& geometry,
                                  double full_scale) {
  if (!(full_scale > 0.0) || !std::isfinite(full_scale)) {
    throw std::invalid_argument("scaledLayerGrid: full_scale must be finite and > 0 (got " + std::to_string(full_scale) + ")");
  }
  if (layer.type() != CV_32F || layer.rows != geometry.size_y || layer.cols != geometry.size_x) {
    throw std::invalid_argument("scaledLayerGrid: the layer must be CV_32F of the geometry's size");
  }
  if (!known.empty() && (known.type() != CV_8U || known.size() != layer.size())) {
    throw std::invalid_argument("scaledLayerGrid: the known mask must be CV_8U of the layer's size");
  }
  he::OccupancyGrid out;
  out.geometry = geometry;
  out.data.resize(geometry.numCells());
  for (int iy = 0; iy < geometry.size_y; ++iy) {
    const float* v = layer.ptr<float>(iy);
    const std::uint8_t* k = known.empty() ? nullptr : known.ptr<std::uint8_t>(iy);
    for (int ix = 0; ix < geometry.size_x; ++ix) {
      std::int8_t value = he::kOccupancyUnknown;
      if ((k == nullptr || k[ix] != 0) && std::isfinite(v[ix])) {
        const double s = std::clamp(static_cast<double>(v[ix]) / full_scale, 0.0, 1.0);
        value = static_cast<std::int8_t>(std::lround(100.0 * s));
      }
      out.data[geometry.index(ix, iy)] = value;
    }
  }
  return out;
}

he::LaserScan fromLaserScanMsg(const sensor_msgs::LaserScan& msg, const he::Pose2& T_map_sensor) {
  he::LaserScan s;
  s.T_map_sensor = T_map_sensor;
  s.angle_min_rad = msg.angle_min;
  s.angle_increment_rad = msg.angle_increment;
  s.range_min_m = std::isfinite(msg.range_min) && msg.range_min > 0.0f ? msg.range_min : 0.0;
  s.range_max_m = std::isfinite(msg.range_max) && msg.range_max > 0.0f ? msg.range_max : 0.0;
  s.stamp_s = msg.header.stamp.toSec();
  s.ranges_m.resize(msg.ranges.size());
  s.no_return.assign(msg.ranges.size(), 0);
  for (std::size_t i = 0; i < msg.ranges.size(); ++i) {
    const double r = msg.ranges[i];
    // REP-117: +inf = nothing within range; a reading above range_max is not a measurement either.
    const bool none = (std::isinf(r) && r > 0.0) || (s.range_max_m > 0.0 && std::isfinite(r) && r > s.range_max_m);
    if (none && s.range_max_m > 0.0) {
      s.ranges_m[i] = s.range_max_m;
      s.no_return[i] = 1;
    } else {
      s.ranges_m[i] = r;  // NaN, -inf, below-minimum: the map drops them and counts them
    }
  }
  return s;
}

sensor_msgs::LaserScan toLaserScanMsg(const he::LaserScan& scan, const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  const std::size_t n = scan.ranges_m.size();
  msg.angle_min = static_cast<float>(scan.angle_min_rad);
  msg.angle_increment = static_cast<float>(scan.angle_increment_rad);
  msg.angle_max = static_cast<float>(scan.angle_min_rad + (n == 0 ? 0.0 : static_cast<double>(n - 1) * scan.angle_increment_rad));
  msg.time_increment = 0.0f;
  msg.scan_time = 0.0f;
  msg.range_min = static_cast<float>(scan.range_min_m);
  msg.range_max = static_cast<float>(scan.range_max_m);
  msg.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    msg.ranges[i] = scan.isNoReturn(i) ? std::numeric_limits<float>::infinity() : static_cast<float>(scan.ranges_m[i]);
  }
  return msg;
}

he::Pose2 poseFromTransform(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {t.translation.x, t.translation.y, he::wrapAngle(yaw)};
}

geometry_msgs::Transform transformFromPose(const he::Pose2& pose) {
  geometry_msgs::Transform t;
  t.translation.x = pose.x_m;
  t.translation.y = pose.y_m;
  t.translation.z = 0.0;
  t.rotation.z = std::sin(0.5 * pose.theta_rad);
  t.rotation.w = std::cos(0.5 * pose.theta_rad);
  return t;
}

geometry_msgs::Twist toTwist(const he::VelocityCommand& cmd) {
  geometry_msgs::Twist t;
  t.linear.x = cmd.v_mps;
  t.angular.z = cmd.omega_radps;
  return t;
}

he::VelocityCommand fromTwist(const geometry_msgs::Twist& twist) { return {twist.linear.x, twist.angular.z}; }

nav_msgs::Path toPathMsg(const std::vector<he::Point2>& points, const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  path.header.stamp = stamp;
  for (std::size_t i = 0; i < points.size(); ++i) {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose.position = point(points[i], 0.0);
    const std::size_t j = i + 1 < points.size() ? i + 1 : i;
    const std::size_t k = i + 1 < points.size() ? i : (i > 0 ? i - 1 : i);
    const double yaw = std::atan2(points[j].y_m - points[k].y_m, points[j].x_m - points[k].x_m);
    p.pose.orientation.z = std::sin(0.5 * yaw);
    p.pose.orientation.w = std::cos(0.5 * yaw);
    path.poses.push_back(p);
  }
  return path;
}

std::vector<std::vector<he::Point2>> frontierCells(const he::FrontierSet& frontiers, const he::GridGeometry& view_geometry) {
  std::vector<std::vector<he::Point2>> out;
  out.reserve(frontiers.frontiers.size());
  for (const he::Frontier& f : frontiers.frontiers) {
    std::vector<he::Point2>& cells = out.emplace_back();
    cells.reserve(f.cells.size());
    for (const std::int32_t c : f.cells) {
      cells.push_back(view_geometry.cellCentre(c % view_geometry.size_x, c / view_geometry.size_x));
    }
  }
  return out;
}

visualization_msgs::MarkerArray planMarkers(const he::Plan* plan, const std::vector<std::vector<he::Point2>>& frontiers,
                                            const std::string& frame_id, const ros::Time& stamp, const MarkerStyle& style) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray out;
  {
    Marker clear = marker("", 0, Marker::CUBE, frame_id, stamp);
    clear.action = Marker::DELETEALL;
    out.markers.push_back(clear);
  }
  const double z = style.z_m;
  const auto strip = [&](const std::string& ns, int id, const std::vector<he::Point2>& pts, double width,
                         const std_msgs::ColorRGBA& colour) {
    Marker m = marker(ns, id, Marker::LINE_STRIP, frame_id, stamp);
    m.scale.x = width;
    m.color = colour;
    for (const he::Point2& p : pts) m.points.push_back(point(p, z));
    if (m.points.size() >= 2) out.markers.push_back(m);
  };
  const he::SearchTreeSnapshot* tree = plan != nullptr ? plan->tree.get() : nullptr;
  if (tree != nullptr && !tree->nodes.empty()) {
    Marker lines = marker("tree", 0, Marker::LINE_LIST, frame_id, stamp);
    lines.scale.x = style.line_width_m;
    lines.color = rgba(0.85f, 0.85f, 0.95f, 0.7f);
    for (std::size_t i = 1; i < tree->nodes.size(); ++i) {
      if (!validNode(*tree, tree->nodes[i].parent)) continue;
      const std::vector<he::Point2> arc = arcOf(*tree, static_cast<std::int32_t>(i));
      for (std::size_t k = 1; k < arc.size(); ++k) {
        lines.points.push_back(point(arc[k - 1], z));
        lines.points.push_back(point(arc[k], z));
      }
    }
    if (!lines.points.empty()) out.markers.push_back(lines);
    int id = 0;
    for (const std::int32_t child : tree->pareto_set) {
      if (validNode(*tree, child)) strip("pareto", id++, arcOf(*tree, child), 2.0 * style.line_width_m, rgba(1.0f, 0.55f, 0.0f));
    }
    std::vector<he::Point2> best{tree->nodes[0].pose.position()};
    for (const std::int32_t n : tree->best_trajectory) {
      if (!validNode(*tree, n)) continue;
      const std::vector<he::Point2> arc = arcOf(*tree, n);
      best.insert(best.end(), arc.begin() + (arc.size() > 1 ? 1 : 0), arc.end());
    }
    strip("best_trajectory", 0, best, style.path_width_m, rgba(0.1f, 0.8f, 0.2f));
    if (!tree->best_trajectory.empty() && validNode(*tree, tree->best_trajectory.front())) {
      strip("first_action", 0, arcOf(*tree, tree->best_trajectory.front()), 2.0 * style.path_width_m, rgba(1.0f, 0.1f, 0.1f));
    }
  }
  if (plan != nullptr && plan->mode != he::PlanMode::kLocal) {
    strip("global_path", 0, plan->path, style.path_width_m, rgba(0.2f, 0.4f, 1.0f));
  }
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    if (frontiers[i].empty()) continue;
    Marker m = marker("frontiers", static_cast<int>(i), Marker::POINTS, frame_id, stamp);
    m.scale.x = m.scale.y = style.frontier_point_m;
    m.color = heightColor(static_cast<double>(i % 7), 0.0, 7.0);  // distinct hues for neighbouring clusters
    for (const he::Point2& p : frontiers[i]) m.points.push_back(point(p, z));
    out.markers.push_back(m);
  }
  return out;
}

std_msgs::ColorRGBA heightColor(double z_m, double z_min_m, double z_max_m) {
  // octomap_server's heightMapColor (colour factor 0.8): hue from the normalised height.
  const double span = z_max_m - z_min_m;
  const double t = span > 0.0 ? std::clamp((z_m - z_min_m) / span, 0.0, 1.0) : 0.0;
  double h = (1.0 - t) * 0.8;
  h -= std::floor(h);
  h *= 6.0;
  const int i = static_cast<int>(std::floor(h));
  double f = h - i;
  if (!(i & 1)) f = 1.0 - f;
  const float v = 1.0f, m = 0.0f, n = static_cast<float>(1.0 - f);
  switch (i) {
    case 6:
    case 0: return rgba(v, n, m);
    case 1: return rgba(n, v, m);
    case 2: return rgba(m, v, n);
    case 3: return rgba(m, n, v);
    case 4: return rgba(n, m, v);
    case 5: return rgba(v, m, n);
    default: return rgba(1.0f, 0.5f, 0.5f);
  }
}

visualization_msgs::MarkerArray octreeMarkers(const std::vector<he::OccupancyOctree::Voxel>& voxels,
                                              const std::string& frame_id, const ros::Time& stamp, double z_min_m,
                                              double z_max_m) {
  using visualization_msgs::Marker;
  constexpr int kMaxDepth = 16;  // OctoMap's tree depth
  std::map<int, Marker> by_depth;
  for (const he::OccupancyOctree::Voxel& v : voxels) {
    auto it = by_depth.find(v.depth);
    if (it == by_depth.end()) {
      Marker m = marker("occupied_voxels", v.depth, Marker::CUBE_LIST, frame_id, stamp);
      m.scale.x = m.scale.y = m.scale.z = v.size_m;
      m.color = rgba(1.0f, 1.0f, 1.0f);
      it = by_depth.emplace(v.depth, m).first;
    }
    geometry_msgs::Point p;
    p.x = v.x_m;
    p.y = v.y_m;
    p.z = v.z_m;
    it->second.points.push_back(p);
    it->second.colors.push_back(heightColor(v.z_m, z_min_m, z_max_m));
  }
  visualization_msgs::MarkerArray out;
  for (int d = 0; d <= kMaxDepth; ++d) {
    auto it = by_depth.find(d);
    if (it != by_depth.end()) {
      out.markers.push_back(it->second);
    } else {
      Marker m = marker("occupied_voxels", d, Marker::CUBE_LIST, frame_id, stamp);
      m.action = Marker::DELETE;
      out.markers.push_back(m);
    }
  }
  return out;
}

sensor_msgs::PointCloud2 octreeCloud(const std::vector<he::OccupancyOctree::Voxel>& voxels, const std::string& frame_id,
                                     const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(voxels.size());
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(voxels.size());
  cloud.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), zz(cloud, "z");
  for (const he::OccupancyOctree::Voxel& v : voxels) {
    *x = static_cast<float>(v.x_m);
    *y = static_cast<float>(v.y_m);
    *zz = static_cast<float>(v.z_m);
    ++x;
    ++y;
    ++zz;
  }
  return cloud;
}

}  // namespace hilbert_explorer_ros
