library: tabletop_extras
description: Pick the plate from the bin side of the table, then carry it into the bin.
skills:
  pick:
    type: side_pick
    roles: [generator]
    params: {object: plate, fixture: table, side: "-y"}
  transport:
    type: transport
    roles: [connector]
    params: {object: plate}
