"""pydelaunay"""
