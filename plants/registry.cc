#include "plants/registry.h"

namespace gaitproof {

void RegisterBuiltinPlants() {
  static const bool done = [] {
    RegisterBuiltinPlantsInto(Plants());
    return true;
  }();
  (void)done;
}

const PlantRegistry& BuiltinPlants() {
  RegisterBuiltinPlants();
  return Plants();
}

}  // namespace gaitproof
