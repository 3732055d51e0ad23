#include "formats/action_task.h"

#include <stdexcept>

#include "formats/input_error.h"
#include "learn/make_task.h"
#include "learn/recorded.h"

namespace kine::formats {

LoadedAction loadAction(const std::string& path) {
  LoadedAction a;
  a.file = readActionFile(path);
  try {
    a.task = learn::makeTask(a.file.options.kind, makeBiped(a.file.character), a.file.options, a.file.scene);
  } catch (const std::invalid_argument& e) {  // not expected: the reader made this task to check the options
    throw InputError(path + ": " + e.what());
  }
  if (a.file.resimulate) checkVersion1(path, *a.task, learn::replayActions(*a.task, a.file.recorded.actions), a.file);
  return a;
}

}  // namespace kine::formats
