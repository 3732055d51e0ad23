// learn/make_task.h: one factory for every task kind; what it makes is the task the kind's own
// constructor makes, and the interface says what callers used to cast for.
#include "learn/make_task.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"

namespace kine::learn {
namespace {

learn::DoorSceneOptions grabScene() {
  learn::DoorSceneOptions s;
  s.wall_distance = 2.0f;
  learn::SceneBox table, cup;
  table.name = "table";
  table.box.center = {-0.2f, 0.45f, 0.87f};
  table.box.half_extents = {0.5f, 0.45f, 0.25f};
  cup.name = "cup";
  cup.box.center = {-0.22f, 0.95f, 0.70f};
  cup.box.half_extents = {0.04f, 0.05f, 0.04f};
  s.obstacles = {table, cup};
  return s;
}

void expectSameTask(const Task& made, const Task& direct) {
  EXPECT_EQ(made.kind(), direct.kind());
  EXPECT_EQ(made.stateCount(), direct.stateCount());
  ASSERT_EQ(made.actionCount(), direct.actionCount());
  for (int a = 0; a < made.actionCount(); ++a) EXPECT_EQ(made.action(a).name, direct.action(a).name);
  EXPECT_EQ(made.startState(), direct.startState());
  EXPECT_EQ(made.eventName(), direct.eventName());
}

TEST(MakeTask, MakesTheDoorTaskItsConstructorMakes) {
  for (const Control control : {Control::kFk, Control::kIk, Control::kFk6}) {
    TaskOptions o;
    o.control = control;
    const std::unique_ptr<Task> made = makeTask(TaskKind::kDoor, makeBiped(), o, learn::DoorSceneOptions{});
    expectSameTask(*made, DoorTask(makeBiped(), o));
    EXPECT_STREQ(made->eventField(), "door");
    EXPECT_EQ(made->movedObject(), -1);
    EXPECT_EQ(made->eventHinge(), 0);
    EXPECT_FALSE(made->eventHeld());
  }
}

TEST(MakeTask, MakesTheGrabTaskItsConstructorMakes) {
  TaskOptions o;
  o.kind = TaskKind::kGrab;
  o.control = Control::kIk;
  const std::unique_ptr<Task> made = makeTask(TaskKind::kGrab, makeBiped(), o, grabScene());
  const GrabTask direct(makeBiped(), o, grabScene());
  expectSameTask(*made, direct);
  EXPECT_STREQ(made->eventField(), "hand");
  EXPECT_EQ(made->movedObject(), direct.object());
  EXPECT_EQ(made->eventHinge(), -1);
}

TEST(MakeTask, APulledDoorHoldsItsEvent) {
  learn::DoorSceneOptions toward;
  toward.swing_toward = true;
  const std::unique_ptr<Task> made = makeTask(TaskKind::kDoor, makeBiped(), TaskOptions{}, toward);
  EXPECT_TRUE(made->eventHeld());
  // Its words: closed, then opens (taken hold of), held, swings open (let go of), open.
  using S = EventStage;
  EXPECT_EQ(made->eventWord(S::kBefore, S::kBefore, true), "closed");
  EXPECT_EQ(made->eventWord(S::kBefore, S::kHeld, false), "opens");
  EXPECT_EQ(made->eventWord(S::kHeld, S::kHeld, false), "held");
  EXPECT_EQ(made->eventWord(S::kHeld, S::kAfter, false), "swings open");
  EXPECT_EQ(made->eventWord(S::kAfter, S::kAfter, false), "open");
  // Each word reads back to the stage it was written for.
  for (const auto& [was, is] : {std::pair{S::kBefore, S::kHeld}, {S::kHeld, S::kHeld}, {S::kHeld, S::kAfter}, {S::kAfter, S::kAfter}}) {
    const Task::EventWordRead read = made->readEventWord(was, made->eventWord(was, is, false), false);
    EXPECT_TRUE(read.ok);
    EXPECT_EQ(read.stage, is);
  }
  EXPECT_FALSE(made->readEventWord(S::kAfter, "closed", false).ok);
  EXPECT_EQ(made->stepNote(S::kBefore, S::kHeld), " (takes hold of the door)");
}

TEST(MakeTask, TheWordsOfATwoStageEventReadBack) {
  const std::unique_ptr<Task> made = makeTask(TaskKind::kDoor, makeBiped(), TaskOptions{}, learn::DoorSceneOptions{});
  using S = EventStage;
  EXPECT_EQ(made->eventWord(S::kBefore, S::kAfter, false), "opens");
  EXPECT_EQ(made->readEventWord(S::kBefore, "opens", false).stage, S::kAfter);
  EXPECT_EQ(made->readEventWord(S::kBefore, "closed", false).stage, S::kBefore);
  const Task::EventWordRead wrong = made->readEventWord(S::kAfter, "closed", false);
  EXPECT_FALSE(wrong.ok);
  EXPECT_EQ(wrong.expected, "\"open\" once it has happened");
  EXPECT_EQ(made->stepNote(S::kBefore, S::kAfter), " (door opens)");
  EXPECT_EQ(made->stepNote(S::kAfter, S::kAfter), "");
}

TEST(MakeTask, ThrowsAsTheConstructorDoes) {
  TaskOptions o;
  o.step_degrees = 0.0f;
  EXPECT_THROW(makeTask(TaskKind::kDoor, makeBiped(), o, learn::DoorSceneOptions{}), std::invalid_argument);
  TaskOptions grab;
  grab.kind = TaskKind::kGrab;
  EXPECT_THROW(makeTask(TaskKind::kGrab, makeBiped(), grab, learn::DoorSceneOptions{}), std::invalid_argument);  // no cup in the scene
}

}  // namespace
}  // namespace kine::learn
