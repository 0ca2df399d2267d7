// Loader for the OpenACC platoon layout (JRC OpenACC database, e.g. the ZalaZONE files in
// data/openacc-zalazone/, see its PROVENANCE.md):
//   5 metadata lines  Date,.. / Vehicle_order,.. / Number_of_vehicles,.. / ACC,.. / Distance_setting,..
//   header            Time,Speed<k>,E<k>,N<k>,...,IVS<k>,...
//   rows              one per sample on a uniform clock (10 Hz in the shipped files)
// Vehicle ids are the column numbers k ("2", "3", ...). IVS<k> is the bumper-to-bumper spacing
// between vehicle k and the vehicle behind it, k+1, so it becomes vehicle k+1's gap to its leader
// k (checked on the data: d IVS<k>/dt tracks Speed<k> - Speed<k+1>, see `learn2drive data
// consistency`). A vehicle without an IVS<k-1> column has no measured leader (the lead).
// Blank cells are missing samples; short holes are bridged, longer ones split segments (see
// trajectory.h). Negative IVS noise is kept as measured.
// Throws DataError("<file>:<line>: <problem>") for a missing file, a missing metadata line or
// header, a row with the wrong number of cells, a cell that is not a number, a missing or
// non-uniform Time, or an IVS<k> column without a Speed<k+1> column.
#pragma once

#include "tools/data/trajectory.h"

#include <string>

namespace l2d::data {

Dataset load_openacc(const std::string& path);

}  // namespace l2d::data
