#include "learn/make_task.h"

#include "learn/door_task.h"
#include "learn/grab_task.h"

namespace kine::learn {

std::unique_ptr<Task> makeTask(TaskKind kind, const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene) {
  switch (kind) {
    case TaskKind::kDoor: return std::make_unique<DoorTask>(skeleton, options, scene);
    case TaskKind::kGrab: return std::make_unique<GrabTask>(skeleton, options, scene);
  }
  return std::make_unique<DoorTask>(skeleton, options, scene);
}

}  // namespace kine::learn
