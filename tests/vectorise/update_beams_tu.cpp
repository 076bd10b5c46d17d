// One instantiation of update_beams, compiled by tests/vectorise/check.cmake
// with the example programs' flags and the vectoriser's report: the check
// fails when the beam loop stops vectorising.
#include <dbm/beam_arrays.hpp>

template void dbm::update_beams<dbm::model<DBM_EFFECTS>, DBM_LOOP, DBM_SCALAR>(
    dbm::beam_arrays<DBM_SCALAR>&, std::size_t, std::size_t, const DBM_SCALAR*, const DBM_SCALAR*,
    dbm::beam_load_arrays<DBM_SCALAR>&);
