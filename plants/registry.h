#pragma once
/// The plants of this build (plants/CMakeLists.txt lists them; each folder registers itself
/// through its registration function).
#include "core/plant_registry.h"

namespace gaitproof {

/// Adds every plant of this build to Plants(), once (later calls do nothing).
void RegisterBuiltinPlants();

/// Plants() with the plants of this build registered.
const PlantRegistry& BuiltinPlants();

/// Generated: calls each plant folder's registration function on `registry`.
void RegisterBuiltinPlantsInto(PlantRegistry& registry);

}  // namespace gaitproof
