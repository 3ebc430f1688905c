#pragma once

#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

// Occluders (SceneParameters::occluders) that domain randomization adds. Each is a few boxes;
// all are labelled background and hide the stair surfaces and lines behind them.

// A person standing on the flight: shoes, legs and hips, one foot on a tread, the other on the
// same or the next tread.
void addPersonOnFlight(SeededRandom& random, SceneParameters& scene);

// Handrails along the flight, at a random height over the nosing line: on balusters standing on
// the treads (open sides, with probability style.balusters) or wall-mounted.
void addHandrails(SeededRandom& random, const DomainRandomization& style, SceneParameters& scene);

// The camera holder's feet and shins just ahead of the camera: on the floor, or one on the first
// tread when the camera stands close to it; on the landing when it looks down the flight.
void addOwnFeet(SeededRandom& random, SceneParameters& scene);

// Drops every occluder the camera is inside of or closer to than `clearance` (metres).
void keepCameraClear(SceneParameters& scene, double clearance);

}  // namespace synth
}  // namespace stairnet
