#include "pathwarp/planner/body_geometry.h"

#include <algorithm>
#include <cmath>

namespace pathwarp {

std::vector<BodyRectangle> BodyRectangles(const VehicleGeometry& vehicle) {
  std::vector<BodyRectangle> rects;
  const TractorGeometry& t = vehicle.tractor;
  rects.push_back({-t.rear_overhang, t.length - t.rear_overhang, 0.5 * t.width});
  for (const TrailerGeometry& tr : vehicle.trailers) {
    rects.push_back({-tr.rear_overhang, tr.body_length - tr.rear_overhang, 0.5 * tr.width});
  }
  return rects;
}

std::vector<BodyPoint> OutlinePoints(const std::vector<BodyRectangle>& rects, int count) {
  std::vector<BodyPoint> points;
  if (rects.empty() || count <= 0) return points;
  double total = 0;
  std::vector<double> perimeter;
  for (const BodyRectangle& r : rects) {
    perimeter.push_back(2 * (r.front - r.rear) + 4 * r.half_width);
    total += perimeter.back();
  }
  // share of each body, proportional to its perimeter (largest remainder)
  std::vector<int> share(rects.size());
  int given = 0;
  for (size_t b = 0; b < rects.size(); ++b) {
    share[b] = static_cast<int>(std::floor(count * perimeter[b] / total));
    given += share[b];
  }
  for (size_t b = 0; given < count; b = (b + 1) % rects.size(), ++given) ++share[b];
  for (size_t b = 0; b < rects.size(); ++b) {
    const BodyRectangle& r = rects[b];
    const Eigen::Vector2d corners[4] = {{r.rear, -r.half_width},
                                        {r.front, -r.half_width},
                                        {r.front, r.half_width},
                                        {r.rear, r.half_width}};
    // walk the outline from the rear-right corner, points evenly by arc length
    // starting at a corner; with a multiple of 4 points and a square body the
    // corners are hit exactly, otherwise corners come first when share >= 4
    const int k = share[b];
    std::vector<Eigen::Vector2d> local;
    if (k >= 4) {
      for (const Eigen::Vector2d& c : corners) local.push_back(c);
      // remaining points on the edges, in proportion to their lengths
      const int rest = k - 4;
      const double len[4] = {r.front - r.rear, 2 * r.half_width, r.front - r.rear,
                             2 * r.half_width};
      const double sum = perimeter[b];
      std::vector<int> per_edge(4);
      int g = 0;
      for (int e = 0; e < 4; ++e)
        g += per_edge[e] = static_cast<int>(std::floor(rest * len[e] / sum));
      for (int e = 0; g < rest; e = (e + 1) % 4, ++g) ++per_edge[e];
      for (int e = 0; e < 4; ++e) {
        const Eigen::Vector2d a = corners[e], c = corners[(e + 1) % 4];
        for (int i = 1; i <= per_edge[e]; ++i)
          local.push_back(a + (c - a) * i / (per_edge[e] + 1.0));
      }
    } else {
      for (int i = 0; i < k; ++i) local.push_back(corners[i]);
    }
    for (const Eigen::Vector2d& p : local) points.push_back({static_cast<int>(b), p});
  }
  return points;
}

namespace {

// q = p + a e(th) + b n(th) for body point (a, b), e(th) = (c, s)
Eigen::Vector2d PointInWorld(const Eigen::Vector2d& p, const Eigen::Vector2d& e,
                             const Eigen::Vector2d& p_B) {
  const double c = e.x(), s = e.y();
  return p + Eigen::Vector2d(p_B.x() * c - p_B.y() * s, p_B.x() * s + p_B.y() * c);
}

}  // namespace

void BodyPointPosition(const TractorTrailerModel& model,
                       const TractorTrailerModel::BodyFrames& frames, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W) {
  Eigen::Vector2d p;
  model.BodyPose(frames, x, point.body, &p, nullptr);
  *q_W = PointInWorld(p, frames.e[point.body], point.p_B);
}

void BodyPointPosition(const TractorTrailerModel& model,
                       const TractorTrailerModel::BodyFrames& frames, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Ref<Eigen::Matrix2Xd> dq_dx) {
  BodyPointPosition(model, frames, point, x, q_W);
  model.BodyPoseJacobian(frames, point.body, dq_dx);
  const double c = frames.e[point.body].x(), s = frames.e[point.body].y();
  const double a = point.p_B.x(), b = point.p_B.y();
  dq_dx.col(model.heading_index(point.body)) += Eigen::Vector2d(-a * s - b * c, a * c - b * s);
}

void BodyPointPosition(const TractorTrailerModel& model, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Ref<Eigen::Matrix2Xd> dq_dx) {
  TractorTrailerModel::BodyFrames frames;
  model.Frames(x, &frames);
  BodyPointPosition(model, frames, point, x, q_W, dq_dx);
}

void BodyPointPosition(const TractorTrailerModel& model, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Matrix<double, 2, Eigen::Dynamic>* dq_dx) {
  TractorTrailerModel::BodyFrames frames;
  model.Frames(x, &frames);
  if (dq_dx) {
    BodyPointPosition(model, frames, point, x, q_W, Eigen::Ref<Eigen::Matrix2Xd>(*dq_dx));
  } else {
    BodyPointPosition(model, frames, point, x, q_W);
  }
}

Polygon BodyOutline(const TractorTrailerModel& model, const BodyRectangle& rect,
                    const Eigen::Ref<const Eigen::VectorXd>& x, int body) {
  Polygon out;
  TractorTrailerModel::BodyFrames frames;
  model.Frames(x, &frames);
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(rect.rear, -rect.half_width), Eigen::Vector2d(rect.front, -rect.half_width),
        Eigen::Vector2d(rect.front, rect.half_width),
        Eigen::Vector2d(rect.rear, rect.half_width)}) {
    Eigen::Vector2d q;
    BodyPointPosition(model, frames, {body, c}, x, &q);
    out.push_back(q);
  }
  return out;
}

}  // namespace pathwarp
