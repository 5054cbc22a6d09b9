#include "engine/plants.h"

#include "engine/campaign.h"
#include "plants/lipm/lipm_plant.h"
#ifdef GAITPROOF_HAVE_GTX3
#include "plants/gtx3/gtx3_plant.h"
#endif

namespace gaitproof {

std::string RepositoryRoot() { return GAITPROOF_SOURCE_DIR; }

std::unique_ptr<Plant> MakePlant(const Campaign& c) {
  if (c.plant == "lipm") return MakeLipmPlant(c.robot.spec, c.lipm);
#ifdef GAITPROOF_HAVE_GTX3
  if (c.plant == "gtx3") return MakeGtx3Plant(c.robot.spec, RepositoryRoot());
#endif
  throw InputError("plant '" + c.plant + "' is not available in this build");
}

std::vector<std::string> PlantChannels(const Campaign& c) { return MakePlant(c)->FaultChannels(); }

}  // namespace gaitproof
