# clastic_dem: the DEM engine (issue 3). Depends on core only, never on deal.II.
