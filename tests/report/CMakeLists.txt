# Comparison sheets (report/sheet.h): layout, text, heat maps and the colour bar.
illum_test(report_sheet_test SOURCES sheet_test.cpp LIBS illum_report illum_io LABEL unit)
