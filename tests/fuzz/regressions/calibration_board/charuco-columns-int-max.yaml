rtcal_board: 1
name: charuco-a4
type: charuco
inner_corners: {columns: 2147483647, rows: 5}
square: {value: 30, unit: mm}
marker: {value: 22, unit: mm}
dictionary: DICT_5X5_100
