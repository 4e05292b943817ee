# diffusion plugin
