#pragma once
/// The plant registry: one line per plant. The engine knows plants only through this.
#include <memory>
#include <string>
#include <vector>

#include "core/plant.h"

namespace gaitproof {

struct Campaign;

/// Creates the campaign's plant. Throws InputError for a plant this build does not have.
std::unique_ptr<Plant> MakePlant(const Campaign& campaign);

/// The fault channels the campaign's plant declares.
std::vector<std::string> PlantChannels(const Campaign& campaign);

/// Repository root (for files the robot spec names relative to it, such as the URDF).
std::string RepositoryRoot();

}  // namespace gaitproof
