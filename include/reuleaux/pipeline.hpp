// Umbrella header of the pipeline room: parts loaded and prepared, run_pipeline and its options, the grasp stage.
#pragma once

#include <reuleaux/pipeline/grasp_part.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
