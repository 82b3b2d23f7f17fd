// Reeds-Shepp shortest paths (Reeds & Shepp 1990, section 8).
//
// Everything is solved for a unit turning radius with the start at the origin
// heading along +x and the goal at (x, y, phi). Each base word below is
// derived from the chain of turning-circle centres: a left circle through a
// pose (p, theta) has its centre at p + (-sin theta, cos theta), a right one
// at p + (sin theta, -cos theta), so where an arc ends tangentially on the
// next circle the two centres differ by 2 (sin theta, -cos theta) (left to
// right) and straight segments shift them along (cos theta, sin theta). The
// start's left circle is at c1 = (0, 1); the goal's left circle at
// (x - sin phi, y + cos phi), its right circle at (x + sin phi, y - cos phi).
// Writing the difference of the first and last centre in terms of the
// segment lengths and solving gives each closed form.
//
// The other words of each family come from three symmetries of the goal:
//   time flip  (x, y, phi) -> (-x, y, -phi): every length changes sign;
//   reflection (x, y, phi) -> (x, -y, -phi): left and right swap;
//   backwards  (x, y, phi) -> (x cos phi + y sin phi, x sin phi - y cos phi, phi):
//              the same word driven in reverse order (the reversed path from
//              the goal back to the start, time flipped).
#include "pathwarp/planner/reeds_shepp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {

constexpr double kHalfPi = 0.5 * kPi;
// segments shorter than this (unit radius) are dropped from a path
constexpr double kZeroLength = 1e-12;
// a length that a word's sign pattern requires to be >= 0 may be this
// negative (unit radius) from round-off
constexpr double kSignSlack = 1e-10;

bool NonNegative(double l) { return l >= -kSignSlack; }
bool NonPositive(double l) { return l <= kSignSlack; }

using Type = RsSegmentType;
constexpr Type kL = Type::kLeft;
constexpr Type kS = Type::kStraight;
constexpr Type kR = Type::kRight;

// angle wrapped to [-pi, pi]

// The lengths of one base word (unit radius), written into l[0..n-1];
// false when the goal is out of the word's reach or the lengths do not have
// the word's sign pattern (Reeds & Shepp's sufficient family: the first arc
// forward, the others as in the word's name; every other sign pattern is
// an image under the symmetries or not shortest).
// sphi, cphi: sin and cos of phi.
using WordSolver = bool (*)(double x, double y, double phi, double sphi, double cphi, double* l);

// CSC, same turning: L S L. The straight joins the two left circles:
// c = c_goal - c1 = u (cos t, sin t).
bool SolveLSL(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x - sphi, cy = y - 1.0 + cphi;
  const double t = std::atan2(cy, cx);
  l[0] = t;
  l[1] = std::hypot(cx, cy);
  l[2] = WrapAngle(phi - t);
  return NonNegative(l[0]) && NonNegative(l[2]);  // L+ S+ L+
}

// CSC, opposite turning: L S R (inner tangent of the start's left and the
// goal's right circle): c = R(t) (u, -2), so |c| >= 2.
bool SolveLSR(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x + sphi, cy = y - 1.0 - cphi;
  const double d2 = cx * cx + cy * cy;
  if (d2 < 4.0) return false;
  const double u = std::sqrt(d2 - 4.0);
  const double t = WrapAngle(std::atan2(cy, cx) + std::atan2(2.0, u));
  l[0] = t;
  l[1] = u;
  l[2] = WrapAngle(t - phi);
  return NonNegative(l[0]) && NonNegative(l[2]);  // L+ S+ R+
}

// CCC: L+ R- L (a backward middle arc u <= 0 on a right circle touching
// both left circles): c = 4 sin(u/2) (cos(t - u/2), sin(t - u/2)), |c| <= 4.
bool SolveLRL(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x - sphi, cy = y - 1.0 + cphi;
  const double d = std::hypot(cx, cy);
  if (d > 4.0) return false;
  const double u = -2.0 * std::asin(0.25 * d);
  const double t = WrapAngle(std::atan2(cy, cx) + 0.5 * u + kPi);
  l[0] = t;
  l[1] = u;
  l[2] = WrapAngle(phi - t + u);
  return NonNegative(l[0]);  // L+ R- L+ or L+ R- L-
}

// CCCC with C Cu | Cu C: L t, R u, L -u, R v with 0 <= u <= pi/3. In complex
// form c/2 = -i e^{i(t-u)} (2 cos u - 1), so |c| = 4 cos u - 2.
bool SolveLRLRa(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x + sphi, cy = y - 1.0 - cphi;
  const double cos_u = 0.25 * (std::hypot(cx, cy) + 2.0);
  if (cos_u > 1.0) return false;
  const double u = std::acos(cos_u);
  const double t = WrapAngle(std::atan2(cy, cx) + u + kHalfPi);
  l[0] = t;
  l[1] = u;
  l[2] = -u;
  l[3] = WrapAngle(t - 2.0 * u - phi);
  return NonNegative(l[0]) && NonPositive(l[3]);  // L+ R+ L- R-
}

// CCCC with C | Cu Cu | C: L t, R u, L u, R v with u <= 0. In complex form
// c/2 = -i e^{it} (2 - e^{-iu}), so |c|^2 = 4 (5 - 4 cos u).
bool SolveLRLRb(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x + sphi, cy = y - 1.0 - cphi;
  const double cos_u = (20.0 - cx * cx - cy * cy) / 16.0;
  if (cos_u > 1.0 || cos_u < -1.0) return false;
  const double u = -std::acos(cos_u);
  const double sin_u = -std::sqrt(std::max(0.0, 1.0 - cos_u * cos_u));  // u in [-pi, 0]
  const double t = WrapAngle(std::atan2(cy, cx) + kHalfPi - std::atan2(sin_u, 2.0 - cos_u));
  l[0] = t;
  l[1] = u;
  l[2] = u;
  l[3] = WrapAngle(t - phi);
  return NonNegative(l[0]) && NonNegative(l[3]);  // L+ R- L- R+
}

// CCSC: L t, R -pi/2, S u, L v. c = R(t) (-2, -(2 - u)), so 2 - u =
// sqrt(|c|^2 - 4).
bool SolveLRSL(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x - sphi, cy = y - 1.0 + cphi;
  const double d2 = cx * cx + cy * cy;
  if (d2 < 4.0) return false;
  const double r = std::sqrt(d2 - 4.0);
  const double t = WrapAngle(std::atan2(cy, cx) + std::atan2(r, -2.0));
  l[0] = t;
  l[1] = -kHalfPi;
  l[2] = 2.0 - r;
  l[3] = WrapAngle(phi - t - kHalfPi);
  return NonNegative(l[0]) && NonPositive(l[2]) && NonPositive(l[3]);  // L+ R- S- L-
}

// CCSC: L t, R -pi/2, S u, R v. c = (2 - u) (sin t, -cos t).
bool SolveLRSR(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x + sphi, cy = y - 1.0 - cphi;
  const double t = WrapAngle(std::atan2(cy, cx) + kHalfPi);
  l[0] = t;
  l[1] = -kHalfPi;
  l[2] = 2.0 - std::hypot(cx, cy);
  l[3] = WrapAngle(t + kHalfPi - phi);
  return NonNegative(l[0]) && NonPositive(l[2]) && NonPositive(l[3]);  // L+ R- S- R-
}

// CCSCC: L t, R -pi/2, S u, L -pi/2, R v. c = R(t) (-2, -(4 - u)).
bool SolveLRSLR(double x, double y, double phi, double sphi, double cphi, double* l) {
  const double cx = x + sphi, cy = y - 1.0 - cphi;
  const double d2 = cx * cx + cy * cy;
  if (d2 < 4.0) return false;
  const double r = std::sqrt(d2 - 4.0);
  const double t = WrapAngle(std::atan2(cy, cx) + std::atan2(r, -2.0));
  l[0] = t;
  l[1] = -kHalfPi;
  l[2] = 4.0 - r;
  l[3] = -kHalfPi;
  l[4] = WrapAngle(t - phi);
  return NonNegative(l[0]) && NonPositive(l[2]) && NonNegative(l[4]);  // L+ R- S- L- R+
}

struct BaseWord {
  WordSolver solve;
  int n;
  Type types[5];
  // whether the backwards images are distinct words of the family
  bool backwards;
};

constexpr BaseWord kBaseWords[] = {
    {SolveLSL, 3, {kL, kS, kL}, false},       {SolveLSR, 3, {kL, kS, kR}, false},
    {SolveLRL, 3, {kL, kR, kL}, true},        {SolveLRLRa, 4, {kL, kR, kL, kR}, false},
    {SolveLRLRb, 4, {kL, kR, kL, kR}, false}, {SolveLRSL, 4, {kL, kR, kS, kL}, true},
    {SolveLRSR, 4, {kL, kR, kS, kR}, true},   {SolveLRSLR, 5, {kL, kR, kS, kL, kR}, false},
};

constexpr int CountWords() {
  int n = 0;
  for (const BaseWord& base : kBaseWords) n += base.backwards ? 8 : 4;
  return n;
}
static_assert(CountWords() == kMaxReedsSheppCandidates, "one candidate per word and symmetry");

// A candidate word in unit-radius lengths, driving order.
struct Word {
  Type types[5];
  double l[5];
  int n = 0;
  double Length() const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += std::abs(l[i]);
    return s;
  }
};

// Calls f(word) for every base word under every symmetry that reaches the
// normalized goal (x, y, phi).
template <typename F>
void ForEachWord(double x, double y, double phi, F&& f) {
  const double c = std::cos(phi), s = std::sin(phi);
  for (const BaseWord& base : kBaseWords) {
    for (int backwards = 0; backwards <= (base.backwards ? 1 : 0); ++backwards) {
      const double bx = backwards ? x * c + y * s : x;
      const double by = backwards ? x * s - y * c : y;
      for (int flip = 0; flip < 2; ++flip) {
        for (int reflect = 0; reflect < 2; ++reflect) {
          const double qx = flip ? -bx : bx;
          const double qy = reflect ? -by : by;
          const bool negate = flip != reflect;
          double l[5];
          if (!base.solve(qx, qy, negate ? -phi : phi, negate ? -s : s, c, l)) continue;
          Word w;
          w.n = base.n;
          for (int i = 0; i < base.n; ++i) {
            const int j = backwards ? base.n - 1 - i : i;
            Type type = base.types[j];
            if (reflect && type != kS) type = type == kL ? kR : kL;
            w.types[i] = type;
            w.l[i] = flip ? -l[j] : l[j];
          }
          f(w);
        }
      }
    }
  }
}

void CheckArguments(const Pose2& from, const Pose2& to, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("ReedsShepp: radius: expected a positive finite number, got " +
                                std::to_string(radius));
  }
  for (const double v : {from.x, from.y, from.heading, to.x, to.y, to.heading}) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("ReedsShepp: poses: expected finite x, y and heading");
    }
  }
}

// `to` in the frame of `from`, lengths divided by the radius
void Normalize(const Pose2& from, const Pose2& to, double radius, double* x, double* y,
               double* phi) {
  const double dx = (to.x - from.x) / radius, dy = (to.y - from.y) / radius;
  const double c = std::cos(from.heading), s = std::sin(from.heading);
  *x = c * dx + s * dy;
  *y = -s * dx + c * dy;
  *phi = WrapAngle(to.heading - from.heading);
}

// world units; zero-length segments dropped, neighbours of the same type and
// direction (left where a straight of length 0 was) merged
ReedsSheppPath ToPath(const Word& w, double radius) {
  ReedsSheppPath path;
  for (int i = 0; i < w.n; ++i) {
    if (std::abs(w.l[i]) < kZeroLength) continue;
    const double length = w.l[i] * radius;
    if (path.num_segments > 0) {
      RsSegment& last = path.segments[path.num_segments - 1];
      if (last.type == w.types[i] && (last.length > 0) == (length > 0)) {
        last.length += length;
        continue;
      }
    }
    path.segments[path.num_segments++] = {w.types[i], length};
  }
  return path;
}

Word ShortestWord(const Pose2& from, const Pose2& to, double radius) {
  CheckArguments(from, to, radius);
  double x, y, phi;
  Normalize(from, to, radius, &x, &y, &phi);
  Word best;
  double best_length = std::numeric_limits<double>::infinity();
  ForEachWord(x, y, phi, [&](const Word& w) {
    const double length = w.Length();
    if (length < best_length) {
      best_length = length;
      best = w;
    }
  });
  return best;  // LSL always exists
}

}  // namespace

double ReedsSheppPath::length() const {
  double s = 0;
  for (int i = 0; i < num_segments; ++i) s += std::abs(segments[i].length);
  return s;
}

ReedsSheppPath ShortestReedsSheppPath(const Pose2& from, const Pose2& to, double radius) {
  return ToPath(ShortestWord(from, to, radius), radius);
}

double ReedsSheppDistance(const Pose2& from, const Pose2& to, double radius) {
  return ShortestWord(from, to, radius).Length() * radius;
}

int ReedsSheppCandidates(const Pose2& from, const Pose2& to, double radius,
                         std::array<ReedsSheppPath, kMaxReedsSheppCandidates>* candidates) {
  CheckArguments(from, to, radius);
  double x, y, phi;
  Normalize(from, to, radius, &x, &y, &phi);
  int count = 0;
  ForEachWord(x, y, phi, [&](const Word& w) {
    if (count < kMaxReedsSheppCandidates) (*candidates)[count++] = ToPath(w, radius);
  });
  return count;
}

Pose2 ReedsSheppInterpolate(const Pose2& from, const ReedsSheppPath& path, double radius,
                            double s) {
  Pose2 p = from;
  double remaining = std::max(0.0, s);
  for (int i = 0; i < path.num_segments && remaining > 0.0; ++i) {
    const RsSegment& seg = path.segments[i];
    const double step = std::min(remaining, std::abs(seg.length));
    remaining -= step;
    const double d = seg.length < 0 ? -step : step;  // signed distance driven
    switch (seg.type) {
      case RsSegmentType::kStraight:
        p.x += d * std::cos(p.heading);
        p.y += d * std::sin(p.heading);
        break;
      case RsSegmentType::kLeft: {
        // about the centre p + radius (-sin h, cos h)
        const double h = p.heading + d / radius;
        p.x += radius * (std::sin(h) - std::sin(p.heading));
        p.y += radius * (std::cos(p.heading) - std::cos(h));
        p.heading = h;
        break;
      }
      case RsSegmentType::kRight: {
        // about the centre p + radius (sin h, -cos h)
        const double h = p.heading - d / radius;
        p.x += radius * (std::sin(p.heading) - std::sin(h));
        p.y += radius * (std::cos(h) - std::cos(p.heading));
        p.heading = h;
        break;
      }
    }
  }
  return p;
}

}  // namespace pathwarp
