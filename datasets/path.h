#pragma once
// Reference paths for the driver, parameterised by a distance s (m) along them.
#include <functional>
#include <memory>

namespace mubench {

struct Point2 {
  double x = 0, y = 0;
};

class Path {
 public:
  virtual ~Path() = default;
  virtual Point2 At(double s) const = 0;
};

/// y = f(x) in the world frame, driven in +x: s is x.
class LateralOffsetPath : public Path {
 public:
  explicit LateralOffsetPath(std::function<double(double)> y_of_x) : y_(std::move(y_of_x)) {}
  Point2 At(double s) const override { return {s, y_(s)}; }

 private:
  std::function<double(double)> y_;
};

/// A left-hand circle of radius R through the origin, heading +x there.
class CirclePath : public Path {
 public:
  explicit CirclePath(double radius_m) : r_(radius_m) {}
  Point2 At(double s) const override;

 private:
  double r_;
};

/// Smooth step from 0 to 1 over [0, 1] (half cosine), 0 before and 1 after.
double CosineStep(double u);

}  // namespace mubench
