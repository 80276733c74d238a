// Umbrella header of the report room: the analysis JSON and text, its schema reader, the HTML pages, the grasp report.
#pragma once

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/grasp_report.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/report/schema.hpp>
