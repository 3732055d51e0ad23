// The one place a task is made from its kind: kine learn, an action file read back and every
// tool that bakes one ask here. A new task adds its own files and one line in makeTask.
#pragma once

#include <memory>

#include "kine/scene.h"
#include "kine/skeleton.h"
#include "learn/task.h"

namespace kine::learn {

// The task of `kind` (options.kind is not read) for `skeleton` in the door scene `scene`.
// Throws std::invalid_argument as the task's constructor does.
std::unique_ptr<Task> makeTask(TaskKind kind, const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene);

}  // namespace kine::learn
