# One layer of a SurfaceMap: a value per cell, row-major (row = v index, column = u index).
string name                   # area, work, contacts, intensity, dRa
string unit                   # m^2, J, -, W/m^2, %
float64[] values              # rows * columns values
