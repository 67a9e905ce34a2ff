//! Reading and writing images: OpenEXR (linear float RGB, scan lines, ZIP) and PNG (sRGB 8-bit).
