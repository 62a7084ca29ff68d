"""clinic_app.metrics"""
