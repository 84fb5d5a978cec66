// ODE initialisation and the lifetime of a scene.
#include "worker/sim/ode_scene.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_set>

namespace ribo {
namespace {

void IgnoreOdeMessage(int /*num*/, const char* /*msg*/, va_list /*ap*/) {}

// For dError and dDebug, which abort the process once the handler returns.
[[noreturn]] void ThrowOdeError(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw OdeError("ODE error " + std::to_string(num) + ": " + text);
}

// The worlds' step memory, tracked so that the arena a step holds when ODE throws out of it,
// which ODE never gets back, is freed with the last scene. Process-wide like ODE's own state.
std::unordered_set<void*>& StepBlocks() {
  static std::unordered_set<void*> blocks;
  return blocks;
}
int live_scenes = 0;

void* AllocStepBlock(dsizeint size) {
  void* block = std::malloc(size);
  if (block) StepBlocks().insert(block);
  return block;
}
void* ShrinkStepBlock(void* block, dsizeint /*size*/, dsizeint smaller) {
  void* shrunk = std::realloc(block, smaller);
  if (!shrunk) return block;  // Still valid, and as large as before.
  StepBlocks().erase(block);
  StepBlocks().insert(shrunk);
  return shrunk;
}
void FreeStepBlock(void* block, dsizeint /*size*/) {
  StepBlocks().erase(block);
  std::free(block);
}
const dWorldStepMemoryFunctionsInfo kTrackedStepMemory = {
    sizeof(dWorldStepMemoryFunctionsInfo), &AllocStepBlock, &ShrinkStepBlock, &FreeStepBlock};

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer: the 80 bytes of ODE's threading bookkeeping that a step ODE threw out of keeps
// (see OdeError) are known and bounded; any other leak still fails.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:dxtemplateThreadingImplementation\n";
}
#endif

void EnsureOdeInitialized() {
  static const bool initialized = [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetMessageHandler(&IgnoreOdeMessage);
    dSetErrorHandler(&ThrowOdeError);
    dSetDebugHandler(&ThrowOdeError);
    return true;
  }();
  (void)initialized;
}

OdeScene::OdeScene(bool with_space) {
  EnsureOdeInitialized();
  world_ = dWorldCreate();
  dWorldSetStepMemoryManager(world_, &kTrackedStepMemory);
  ++live_scenes;
  space_ = with_space ? dHashSpaceCreate(nullptr) : nullptr;
  ground_ = dCreatePlane(space_, 0, 0, 1, 0);
  if (!space_) standalone_.push_back(ground_);
  contacts_ = dJointGroupCreate(0);
}

dGeomID OdeScene::AddBox(double lx, double ly, double lz) {
  const dGeomID box = dCreateBox(space_, lx, ly, lz);
  if (!space_) standalone_.push_back(box);
  return box;
}

dGeomID OdeScene::AddHeightfield(dHeightfieldDataID data) {
  heightfields_.push_back(data);
  const dGeomID geom = dCreateHeightfield(space_, data, /*bPlaceable=*/1);
  if (!space_) standalone_.push_back(geom);
  return geom;
}

OdeScene::~OdeScene() {
  dJointGroupDestroy(contacts_);
  for (dGeomID geom : standalone_) dGeomDestroy(geom);
  if (space_) dSpaceDestroy(space_);  // Destroys the geoms it holds.
  for (dHeightfieldDataID data : heightfields_) dGeomHeightfieldDataDestroy(data);
  dWorldDestroy(world_);  // Destroys bodies and joints, frees its step memory.
  if (--live_scenes == 0) {
    for (void* block : StepBlocks()) std::free(block);  // Left by a step ODE threw out of.
    StepBlocks().clear();
  }
}

}  // namespace ribo
