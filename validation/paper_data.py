"""Numbers printed in the paper (Sec. 9.3, Tables 4-8), typed from the text.

Normalized RMS errors over the whole history, each element against its own finest
mesh: displacement of B, and eps_xx, eps_yy, eps_zz at C. Rows: number of triangles.

Attribution of the tables: in the extracted text the table bodies and captions are
interleaved; the rows-to-1568 table is TNL (reference N_m = 16), and the three tables
with rows to 1152 belong to the elements with reference N_m = 14 (SNQ, TN1, TN2), in
caption order. Table 8 (FNMC, reference N_m = 12) did not survive the extraction.
"""

TABLES = {
    "TNL": {128: (3.220e-2, 1.285e-1, 1.337e-1, 1.439e-1),
            288: (1.719e-2, 6.672e-2, 8.657e-2, 8.100e-2),
            512: (9.399e-3, 3.759e-2, 6.271e-2, 4.563e-2),
            800: (5.181e-3, 2.101e-2, 3.926e-2, 2.540e-2),
            1152: (2.677e-3, 1.088e-2, 2.176e-2, 1.317e-2),
            1568: (1.077e-3, 4.411e-3, 9.317e-3, 5.346e-3)},
    "SNQ": {128: (4.949e-4, 9.877e-3, 9.370e-3, 6.810e-3),
            288: (1.235e-4, 4.145e-3, 4.847e-3, 2.578e-3),
            512: (4.268e-5, 2.021e-3, 3.355e-3, 1.444e-3),
            800: (1.647e-5, 1.042e-3, 1.988e-3, 1.034e-3),
            1152: (5.749e-6, 4.936e-4, 1.300e-3, 7.881e-4)},
    "TN1": {128: (1.205e-2, 6.992e-2, 1.497e-1, 9.104e-2),
            288: (6.226e-3, 3.840e-2, 8.437e-2, 4.267e-2),
            512: (3.292e-3, 2.023e-2, 4.396e-2, 2.164e-2),
            800: (1.621e-3, 9.993e-3, 2.219e-2, 1.074e-2),
            1152: (6.254e-4, 3.920e-3, 8.932e-3, 4.263e-3)},
    "TN2": {128: (7.059e-3, 4.038e-2, 8.824e-2, 6.003e-2),
            288: (3.287e-3, 1.840e-2, 4.094e-2, 2.580e-2),
            512: (1.602e-3, 9.028e-3, 2.059e-2, 1.269e-2),
            800: (7.573e-4, 4.425e-3, 1.039e-2, 6.169e-3),
            1152: (2.869e-4, 1.795e-3, 4.593e-3, 2.551e-3)},
    "FNMC": {},      # Table 8: lost in the text extraction
}

#: finest mesh (N_m) each element is compared with in the paper
REFERENCE_NM = {"TNL": 16, "SNQ": 14, "TN1": 14, "TN2": 14, "FNMC": 12}
#: the ANCF rectangle meshes of Sec. 9.3 (elements per side); converged at 14
RECTANGLE_MESHES = (10, 12, 14)

SEC91 = dict(mass=0.786, Ixx=6.6155e-4, Iyy=6.6155e-4, Izz=1.3e-3, T=1.0, dt=5.0e-6)
SEC93 = dict(T=1.0, dt=5.0e-5)
SEC95 = dict(E=2.1e7, T=10.0)
