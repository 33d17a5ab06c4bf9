// What `mscale view` (the browser equalizer, seed 002 §5) reads of an analyze output for a subset
// of its rows: the band sums S_b of Eq. 3 and per-level fields to colour the points by.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/multiscale/pertinent_scales.h"

namespace mscale::app {

/// The rows shown by a viewer of at most `budget` points: every stride-th row from 0, stride =
/// ceil(N / budget); every row when N <= budget. Deterministic: the same file, the same rows.
std::vector<uint32_t> strideRows(size_t n, size_t budget);

/// For each of `rows` (sorted) and each band b, S_b = sum over the band's levels of D^l
/// (/multiscale/displacement), summed in double and stored as float, as multiscale::Equalizer
/// sums them: rows x bands x 3. An empty band gives zeros. Read in row blocks.
std::vector<float> bandSums(const multiscale::Analysis& a, const std::vector<multiscale::LevelRange>& bands,
                            const std::vector<uint32_t>& rows);

/// The displacements D^l of `rows` (sorted): rows x L x 3, read in row blocks.
std::vector<float> displacementRows(const multiscale::Analysis& a, const std::vector<uint32_t>& rows);
/// bandSums from displacements in memory (rows x L x 3, as displacementRows gives them): the same
/// bits, without reading the store again at each region.
std::vector<float> bandSums(const std::vector<float>& displacement, size_t levels, const std::vector<multiscale::LevelRange>& bands);

/// A per-point value at one level for `rows` (sorted): "kappa" (/gls/kappa), "beta"
/// (/pertinence/beta), "nu" (/gls/variation) or "status" (/gls/status, as float). UsageError
/// for another name or a level out of range; InputError when the store lacks the dataset.
std::vector<float> levelField(const multiscale::Analysis& a, const std::string& name, size_t level,
                              const std::vector<uint32_t>& rows);

/// The fields levelField can read from this store.
std::vector<std::string> levelFields(const multiscale::Analysis& a);

/// Colours in [0, 1] (rows x 3) from the analysed input's red, green and blue attributes
/// (8-bit and 16-bit integers by their range, floats as they are when at most 1, else / 255);
/// empty when the store has not all three.
std::vector<float> rgbColours(const multiscale::Analysis& a, const std::vector<uint32_t>& rows);

}  // namespace mscale::app
