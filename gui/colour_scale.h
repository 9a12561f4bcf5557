// SPDX-License-Identifier: MIT
// The false-colour scale of the 3D view: its colours and the top of its range.
#pragma once

#include <vtkDoubleArray.h>
#include <vtkSmartPointer.h>

#include <vector>

class vtkLookupTable;

namespace luxplan::gui {

/// Fills `table` with the view's false colours on a logarithmic scale, blue (lowest) through
/// green and yellow to red (highest and above).
void fillLookupTable(vtkLookupTable* table);

/// The top of the scale for illuminances `values` (lx): the 98th percentile rounded up to 1, 2,
/// 2.5 or 5 × 10^n, so that a few hot spots under the luminaires do not wash out the rest. 0
/// when `values` is empty or all zero.
double niceScaleMaximum(std::vector<double> values);

/// Labels for the colour bar from `lowest` to `highest` lx: 1, 2, 5 × 10^n between them, and both
/// ends.
vtkSmartPointer<vtkDoubleArray> scaleLabels(double lowest, double highest);

}  // namespace luxplan::gui
