from setuptools import setup

setup(
    name='sphreaer-pysph',
    version='0.1.0',
    description='Two-phase SPH of stepped-spillway aeration and dissolved '
                'oxygen (Wan et al. 2017) as a PySPH plugin',
    packages=['sphreaer_pysph', 'sphreaer_pysph.examples'],
    package_dir={'sphreaer_pysph.examples': 'examples'},
    package_data={'sphreaer_pysph': ['data/*.json', '*.pyx']},
    python_requires='>=3.10',
    install_requires=['pysph==1.0b2', 'numpy>=2,<2.4', 'cyarray', 'compyle',
                      'h5py', 'matplotlib', 'mpi4py'],
    extras_require={'opencl': ['pyopencl'], 'test': ['pytest']},
    entry_points={'console_scripts': ['sphreaer = sphreaer_pysph.cli:main']},
)
