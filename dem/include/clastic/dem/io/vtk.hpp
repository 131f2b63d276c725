// ParaView snapshots of a DEM state: one VTK XML PolyData file (.vtp) per snapshot and a .pvd
// collection that lists them with their times (VTK file formats, "XML File Formats":
// PolyData with Points, PointData, Lines, CellData; ParaView's PVD "Collection").
//
// Layout of one snapshot (docs/dem-output.md, "Snapshots"):
//   points 0 .. n-1    the balls, in the System's order, at their positions as stored;
//   points n ..        periodic-image line ends (below), flagged image = 1;
//   point data         radius, velocity, spin, grain_id, ball_id, image;
//   lines              one per touching contact (bond_state 0, or 2 where the pair's bond has
//                      broken) and one per intact bond (bond_state 1), from the first ball of
//                      the pair to the second; broken bonds that no longer touch are not drawn;
//   cell data          force (on the first ball) [N], normal_force (compression positive) [N],
//                      shear_force (magnitude) [N], bond_state, grain_id (the bond's grain, or
//                      the grain both balls share, else -1);
//   field data         TIME and CYCLE (read by ParaView as the time and step), box_lo, box_hi.
// Array names are glossary names (core/src/glossary.cpp).
//
// Periodic images: a line whose pair interacts through a periodic image is drawn to the nearest
// image: from ball i to an extra point at x_i - d (d = x_i - x_j, image included), which carries
// ball j's data but radius 0, so that a Glyph scaled by radius draws real balls only. No line
// ever spans the box.
//
// Encoding: ASCII. Every double is written in its shortest form that reads back to the same
// bits (fmt's default formatting, Steele & White / Ryu), so that a snapshot round-trips
// exactly; integers in decimal. The files are plain UTF-8 XML with no appended section.
//
// Forces are those of the last force pass (as Measures uses them): take snapshots between
// steps, after System::init().
#pragma once

#include "clastic/dem/engine/system.hpp"

#include <string>
#include <vector>

namespace clastic::dem {

/// What a snapshot draws besides the balls.
struct SnapshotContent {
  bool contacts = true; ///< touching pairs as lines
  bool bonds = true;    ///< intact bonds as lines
};

/// Counts of what a snapshot holds.
struct SnapshotCounts {
  std::size_t n_balls = 0;
  std::size_t n_image_points = 0;
  std::size_t n_contacts = 0; ///< lines with bond_state 0 or 2
  std::size_t n_bonds = 0;    ///< lines with bond_state 1
};

/// The .vtp text of the current state of `s`; `counts` (if given) receives what it holds.
[[nodiscard]] std::string vtp_text(const System& s, const SnapshotContent& what = {},
                                   SnapshotCounts* counts = nullptr);

/// Write the snapshot of `s` to `path` atomically (core/files.hpp). Throws IoError.
SnapshotCounts write_vtp(const std::string& path, const System& s,
                         const SnapshotContent& what = {});

/// One entry of a .pvd collection: a time and a file name relative to the .pvd.
struct PvdEntry {
  double time = 0;
  std::string file;
};

/// The .pvd text listing `entries` in the given order.
[[nodiscard]] std::string pvd_text(const std::vector<PvdEntry>& entries);

/// A series of snapshots in folder `dir`: `<stem>_<step>.vtp` (step zero-padded to 9 digits)
/// and the index `<stem>.pvd`, rewritten atomically after every snapshot so that a killed run
/// leaves a valid index of the snapshots it finished. A new series starts a new index (an
/// existing .pvd of the same stem is replaced at the first add()).
class SnapshotSeries {
public:
  /// Creates `dir` if missing. Throws IoError if it cannot.
  SnapshotSeries(std::string dir, std::string stem, SnapshotContent what = {});

  /// Write the snapshot of `s` at its current step and time; returns the .vtp path.
  std::string add(const System& s);

  [[nodiscard]] const std::vector<PvdEntry>& entries() const { return entries_; }
  [[nodiscard]] std::string pvd_path() const;

private:
  std::string dir_, stem_;
  SnapshotContent what_;
  std::vector<PvdEntry> entries_;
};

} // namespace clastic::dem
