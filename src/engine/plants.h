#pragma once
/// The plant registry: one line per plant. The engine knows plants only through this.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/plant.h"

namespace gaitproof {

struct Campaign;

using PlantFactory = std::function<std::unique_ptr<Plant>(const Campaign&)>;

/// Registers a plant under `name` (the campaign's `plant:` key). The built-in plants register
/// themselves; tests register purpose-built plants. Not thread-safe: register before running.
void RegisterPlant(const std::string& name, PlantFactory factory);

/// Names of the registered plants (the values `plant:` accepts), in registration order.
std::vector<std::string> PlantNames();

/// Creates the campaign's plant. Throws InputError for a plant this build does not have.
std::unique_ptr<Plant> MakePlant(const Campaign& campaign);

/// The fault channels the campaign's plant declares.
std::vector<std::string> PlantChannels(const Campaign& campaign);

/// Repository root (for files the robot spec names relative to it, such as the URDF).
std::string RepositoryRoot();

}  // namespace gaitproof
