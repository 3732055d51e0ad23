// The plain scalar form of the separating-axis test, one axis and one early exit at a time.
// kine::overlaps uses SSE where it is available; this form is the fallback elsewhere and is
// tested against the same oracle so that both stay right.
#pragma once

#include "kine/obb.h"

namespace kine::detail {

bool overlapsPortable(const Obb& a, const Obb& b);

}  // namespace kine::detail
