#include "engine/scene/scene.hpp"

#include <limits>

namespace stewart {

void Scene::updateBounds() {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  const auto include = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Shape& s : shapes) {
    // The transformed unit box's corners bound every primitive (each fits in its box).
    const Vec3 half = s.kind == ShapeKind::Box        ? Vec3(s.size / 2.0)
                      : s.kind == ShapeKind::Cylinder ? Vec3(s.size.x(), s.size.y(), s.size.z() / 2.0)
                                                      : Vec3(s.size);
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 local((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                       (corner & 4 ? 1 : -1) * half.z());
      include(s.transform * local);
    }
  }
  for (const Polyline& line : lines)
    for (const Vec3& p : line.points) include(p);
  if (lo.x() > hi.x()) lo = hi = Vec3::Zero();  // empty scene
  bounds_min = lo;
  bounds_max = hi;
}

}  // namespace stewart
